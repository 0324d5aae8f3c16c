"""Time and peak memory of ``coupled_modes(system, 4)``: the first coupled modes of the
flexible panel of section 4.4 on a coarse and a fine mesh.

The system: ``panel_system(h0, n)`` (BFS plate and Q1 gap on the same n x n mesh, simply
supported short sides, open gap edges, the paper's air), h0 = 10 mm and 3 mm, n = 16 (the
paper's mesh) and 128. Each (n, h0) runs in a fresh Python subprocess, so that its peak
resident memory is its own: ``ru_maxrss`` of that child from ``os.wait4`` (Linux: KiB), the
child's RSS after the imports (the baseline) and the wall time of the whole child are
measured by the parent; the child reports the time of ``panel_system`` (assembly of all
frequency-independent matrices) and of ``coupled_modes`` (vacuum modes of the plate by
shift-invert Lanczos, reduction, continuation, and the sparse Rayleigh-functional
iterations, one complex LU each), the number of unknowns and the total of those iterations.

Printed: a cost table per run and the modes (f = |omega| / 2 pi, f_damped = Re omega / 2 pi,
damping ratio xi = Im omega / |omega|, vacuum frequency, generalized added mass, full-problem
iterations, scaled residual). Times are wall-clock on a shared machine; nothing is asserted.
Run: ``python benchmarks/eigen_speed.py [--sizes 16 128] [--gaps-mm 10 3] [--quick]``.
"""

from __future__ import annotations

import os

# BLAS threads set to 1 before numpy is imported: a factorization is 2-10x slower with unset
# BLAS threads on a shared 2-core machine
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

import argparse
import json
import resource
import subprocess
import sys
import time


def child(n: int, h0_mm: float, n_modes: int) -> None:
    """Run in the subprocess: build, solve, print one JSON line."""
    import numpy as np

    from skfem_narrowgap.coupled.modes import coupled_modes
    from skfem_narrowgap.paper.flexible_panel import panel_system

    base_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    system = panel_system(h0_mm * 1e-3, n)
    t_build = time.perf_counter() - t0
    t0 = time.perf_counter()
    m = coupled_modes(system, n_modes)
    t_modes = time.perf_counter() - t0
    out = dict(
        n=n, h0_mm=h0_mm, unknowns=int(system.n), nnz=int(system.nnz),
        plate_dofs=int(system.plates[0].ndofs), gap_dofs=int(system.gap.basis.N),
        t_build=t_build, t_modes=t_modes, base_kib=base_kib,
        f=m.frequency_hz.tolist(), f_damped=m.damped_frequency_hz.tolist(),
        xi=m.damping_ratio.tolist(), f_vac=m.vacuum_frequency_hz.tolist(),
        m_a=m.added_mass.tolist(), its=np.asarray(m.iterations).tolist(),
        residual=m.residual.tolist(),
    )
    print("RESULT " + json.dumps(out), flush=True)


def run(n: int, h0_mm: float, n_modes: int) -> dict:
    """One (n, h0) in a fresh interpreter; its own peak RSS from wait4."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS=os.environ.get("OPENBLAS_NUM_THREADS", "1"))
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, __file__, "--child", str(n), str(h0_mm),
                             str(n_modes)], stdout=subprocess.PIPE, text=True, env=env)
    stdout = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"child n = {n}, h0 = {h0_mm} mm failed ({proc.returncode}):\n"
                           f"{stdout}")
    line = next(ln for ln in stdout.splitlines() if ln.startswith("RESULT "))
    out = json.loads(line[len("RESULT "):])
    out.update(wall=wall, peak_kib=usage.ru_maxrss)
    return out


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[16, 128],
                    help="elements per side (16 128)")
    ap.add_argument("--gaps-mm", type=float, nargs="+", default=[10.0, 3.0],
                    help="gap widths, mm (10 3)")
    ap.add_argument("--n-modes", type=int, default=4, help="coupled modes (4)")
    ap.add_argument("--quick", action="store_true", help="smoke run: 8 and 16, 10 mm")
    ap.add_argument("--child", nargs=3, metavar=("N", "H0_MM", "N_MODES"),
                    help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child(int(args.child[0]), float(args.child[1]), int(args.child[2]))
        return []
    if args.quick:
        args.sizes, args.gaps_mm = [8, 16], [10.0]
    print(__doc__.split("\n\n")[0].replace("\n", " "))
    rows = []
    for h0 in args.gaps_mm:
        for n in args.sizes:
            r = run(n, h0, args.n_modes)
            rows.append(r)
            print(f"  done: {n} x {n}, h0 = {h0:g} mm, {r['wall']:.1f} s, "
                  f"{r['peak_kib'] / 1024:.0f} MiB", flush=True)

    print(f"\ncost of coupled_modes(system, {args.n_modes}) (fresh subprocess per row)")
    print(f"{'n x n':>9} {'h0 mm':>6} {'unknowns':>9} {'nnz(T)':>10} {'build s':>8} "
          f"{'modes s':>8} {'child s':>8} {'its':>4} {'peak MiB':>9} {'base MiB':>9} "
          f"{'peak-base':>10}")
    for r in rows:
        print(f"{r['n']:>4d} x {r['n']:<3d} {r['h0_mm']:6g} {r['unknowns']:9d} {r['nnz']:10d} "
              f"{r['t_build']:8.2f} {r['t_modes']:8.2f} {r['wall']:8.2f} {sum(r['its']):4d} "
              f"{r['peak_kib'] / 1024:9.1f} {r['base_kib'] / 1024:9.1f} "
              f"{(r['peak_kib'] - r['base_kib']) / 1024:10.1f}")

    print("\nmodes (f = |omega|/2 pi, f_d = Re omega/2 pi, xi = Im omega/|omega|, m_a "
          "generalized added mass at unit mean-square w)")
    print(f"{'n x n':>9} {'h0 mm':>6} {'mode':>4} {'f Hz':>9} {'f_d Hz':>9} {'xi %':>7} "
          f"{'f_vac Hz':>9} {'m_a kg':>8} {'its':>4} {'residual':>9}")
    for r in rows:
        for k in range(len(r["f"])):
            print(f"{r['n']:>4d} x {r['n']:<3d} {r['h0_mm']:6g} {k + 1:4d} {r['f'][k]:9.4f} "
                  f"{r['f_damped'][k]:9.4f} {100 * r['xi'][k]:7.3f} {r['f_vac'][k]:9.4f} "
                  f"{r['m_a'][k]:8.2f} {r['its'][k]:4d} {r['residual'][k]:9.1e}")
    return rows


if __name__ == "__main__":
    main()
