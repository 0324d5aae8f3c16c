"""Section 4.4: the flexible solar panel over a wall, first coupled mode against the gap width
(figures 11-13, the added masses quoted in the text), and its mesh convergence.

The panel of eq. (37) (1.675 m x 1.25 m, 2.3496 kg, simply supported on the short sides, free
on the long ones) over a uniform gap of the paper's air with open edges; BFS plate and Q1 gap
on the same n x n mesh (``skfem_narrowgap.paper.flexible_panel.panel_system``).

Table 1 (``flexible_panel_sweep``, 16 x 16 as in the paper, gaps 2 ... 50 mm): the first
coupled mode of the viscothermal model, f1 = |omega_1| / 2 pi (Hz) and the damping ratio xi =
Im omega_1 / |omega_1| (%), the inviscid ("modified wave equation") f1, the shear wave number
s = h0 sqrt(rho0 |omega_1| / mu) at the eigenfrequency, and the generalized added mass m_a =
m_gen (omega_vac^2 / |omega_1|^2 - 1) of the mode at unit mean-square displacement, beside
the paper's quoted 22 kg (10 mm) and 82 kg (3 mm).

Table 2 (``mesh_refinement``, 8, 16, 32, 64 elements per side, h0 = 3 and 10 mm): f1, xi and
m_a per mesh, the change from the previous mesh (d_k = q_k - q_(k-1)) and the observed order
p = log2(|d_(k-1)| / |d_k|) (h halves from mesh to mesh), plus the Richardson estimate
q_k + d_k / (2^p - 1) of the converged value from the last three meshes and the relative
error of the paper's 16 x 16 mesh against it. Nothing is asserted. Run: ``python
benchmarks/flexible_panel.py [--n-elements 16] [--meshes 8 16 32 64] [--quick]``.
"""

from __future__ import annotations

import os

# BLAS threads set to 1 before numpy is imported: a factorization is 2-10x slower with unset
# BLAS threads on a shared 2-core machine
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

import argparse
import math
import time

from skfem_narrowgap.paper.data import FLEXIBLE_PANEL
from skfem_narrowgap.paper.flexible_panel import flexible_panel_sweep, mesh_refinement, panel_mass


def sweep_table(gaps_mm, n: int) -> list[dict]:
    t0 = time.perf_counter()
    rows = flexible_panel_sweep(gaps_mm, n)
    dt = time.perf_counter() - t0
    print(f"Table 1: first coupled mode, {n} x {n} mesh (panel mass {panel_mass():.4f} kg, "
          f"vacuum f1 {rows[0]['f_vacuum_hz']:.4f} Hz); {dt:.1f} s")
    print(f"{'h0_mm':>6} {'f1_hz':>8} {'xi_pct':>7} {'f1_inviscid_hz':>15} "
          f"{'shear_wave_number':>18} {'added_mass_kg':>14} {'quoted_kg':>10} "
          f"{'m_a inviscid kg':>16} {'seconds':>8}")
    for r in rows:
        q = r["quoted_added_mass_kg"]
        qs = "—" if q is None else f"{q:.0f} ({100 * (r['added_mass_kg'] / q - 1):+.1f}%)"
        print(f"{r['h0_mm']:6g} {r['f1_hz']:8.4f} {r['xi_pct']:7.3f} "
              f"{r['f1_inviscid_hz']:15.4f} {r['shear_wave_number']:18.2f} "
              f"{r['added_mass_kg']:14.2f} {qs:>10} {r['added_mass_inviscid_kg']:16.2f} "
              f"{r['seconds']:8.2f}")
    print()
    return rows


def _fmt(x: float | None, spec: str) -> str:
    return "—" if x is None or not math.isfinite(x) else format(x, spec)


def refinement_table(gaps_mm, meshes) -> list[dict]:
    t0 = time.perf_counter()
    rows = mesh_refinement(gaps_mm, meshes)
    dt = time.perf_counter() - t0
    print(f"Table 2: mesh refinement {', '.join(f'{n}x{n}' for n in meshes)}; {dt:.1f} s "
          "(d: change from the previous mesh, p: observed order log2(|d_prev| / |d|))")
    keys = (("f1_hz", "f1 Hz", ".6f"), ("xi_pct", "xi %", ".5f"),
            ("added_mass_kg", "m_a kg", ".4f"))
    for g in gaps_mm:
        sub = sorted((r for r in rows if r["h0_mm"] == float(g)),
                     key=lambda r: r["n_elements"])
        print(f"\n  h0 = {g:g} mm")
        head = f"  {'n':>4} {'unknowns':>9} {'s':>7}"
        for _, label, _ in keys:
            head += f" {label:>11} {'d':>10} {'p':>5}"
        print(head)
        prev: dict = {}
        for r in sub:
            line = f"  {r['n_elements']:>4d} {r['n_dofs']:9d} {r['seconds']:7.2f}"
            for k, _, spec in keys:
                d = r[k] - prev[k][-1] if k in prev else None
                p = None
                if d is not None and len(prev[k]) >= 2:
                    d_prev = prev[k][-1] - prev[k][-2]
                    p = math.log2(abs(d_prev / d)) if d != 0 and d_prev != 0 else None
                line += f" {r[k]:11{spec}} {_fmt(d, '+10.2e'):>10} {_fmt(p, '5.2f'):>5}"
                prev.setdefault(k, []).append(r[k])
            print(line)
        if len(sub) >= 3:
            line = f"  {'Richardson (last 3)':>22}"
            for k, label, spec in keys:
                q0, q1, q2 = prev[k][-3:]
                d1, d2 = q1 - q0, q2 - q1
                if d1 != 0 and d2 != 0 and abs(d2) < abs(d1):
                    p = math.log2(abs(d1 / d2))
                    est = q2 + d2 / (2**p - 1)
                    at16 = next((r[k] for r in sub if r["n_elements"] == 16), None)
                    err = "" if at16 is None else f" (16x16 {100 * (at16 / est - 1):+.3f}%)"
                    line += f"  {label} {est:{spec}}{err}"
                else:
                    line += f"  {label} not monotone"
            print(line)
    print()
    return rows


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n-elements", type=int, default=16, help="mesh of table 1 (16)")
    ap.add_argument("--gaps-mm", type=float, nargs="+",
                    default=list(FLEXIBLE_PANEL["gaps_mm"]), help="gaps of table 1, mm")
    ap.add_argument("--meshes", type=int, nargs="+", default=[8, 16, 32, 64],
                    help="meshes of table 2 (8 16 32 64)")
    ap.add_argument("--refine-gaps-mm", type=float, nargs="+", default=[3.0, 10.0],
                    help="gaps of table 2, mm (3 10)")
    ap.add_argument("--quick", action="store_true",
                    help="smoke run: 8 x 8, gaps 3 10 50 mm; meshes 4 8 16")
    args = ap.parse_args(argv)
    if args.quick:
        args.n_elements, args.gaps_mm, args.meshes = 8, [3.0, 10.0, 50.0], [4, 8, 16]
    print(__doc__.split("\n\n")[0].replace("\n", " "))
    print()
    sweep_table(args.gaps_mm, args.n_elements)
    refinement_table(args.refine_gaps_mm, args.meshes)


if __name__ == "__main__":
    main()
