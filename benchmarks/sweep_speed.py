"""Frequency-sweep speed of :meth:`CoupledPanel.harmonic_response` against the naive loop.

The problem: the flexible panel of section 4.4 (``panel_system(h0, n)``: BFS plate and Q1
gap on the same n x n mesh, simply supported short sides, open gap edges), h0 = 10 mm, a unit
point force off-centre at (0.31, 0.17) m, w probed at the force point (m/N); 200
frequencies, 1-40 Hz, on the 64 x 64 mesh (20 609 unknowns).

Two ways of computing the same transfer function are timed in the same run:

* **package**: ``panel_system`` (all matrices assembled once, frequency-independent) plus one
  ``harmonic_response`` sweep: per frequency a linear combination of five data arrays on one
  CSC pattern, the symmetric scaling ``D T D`` (``D = |diag T|^-1/2``) and one SuperLU
  factorization with ``permc_spec="MMD_AT_PLUS_A"``, ``SymmetricMode`` and a diagonal
  pivot threshold of 0.1.
* **naive**: the loop a user would write from the paper: at each frequency build the plate
  (``Plate(mesh, material)``: basis, stiffness and mass), the gap (``GapFE(mesh, h0=...)``:
  basis, forms) and its ``system_matrix(omega)``, the coupling matrix, the block operator of
  eq. (35) (``sp.bmat``, the paper's unsymmetric form), eliminate the supports and open
  edges by slicing, and solve with ``scipy.sparse.linalg.spsolve`` (SuperLU, its defaults:
  COLAMD ordering, partial pivoting). Only the mesh is made once. When the naive loop would
  exceed ``--naive-budget`` seconds it runs an evenly spaced subset of the frequencies
  (decided from the time of its first frequency) and its total is extrapolated per frequency:
  the printout says so.

The two transfer functions are compared frequency by frequency (largest relative
difference). A third table separates the effect of the ordering alone: the same prebuilt
symmetric matrix ``T(omega)`` (``CoupledPanel.matrix``) at a few frequencies, factorized by
``splu`` with COLAMD or MMD_AT_PLUS_A, unscaled or scaled, with SuperLU's default pivoting or
the package's (``SymmetricMode``, threshold ``PIVOT_THRESHOLD``); each factorization runs in
a forked child with a time limit (``--order-timeout``), the fill ``nnz(L) + nnz(U)`` is
reported and the best of ``--repeats`` runs is kept. A configuration that exceeds the limit
is not retried at the other frequencies.

Times are wall-clock on whatever machine this runs on (shared cores: expect +-20 %); nothing
is asserted. Run: ``python benchmarks/sweep_speed.py [--n-elements 64] [--n-freq 200]
[--quick]``.
"""

from __future__ import annotations

import os

# BLAS threads set to 1 before numpy is imported: a factorization is 2-10x slower with unset
# BLAS threads on a shared 2-core machine
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

import argparse
import multiprocessing as mp
import time

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu, spsolve

from skfem_narrowgap.coupled.loads import PointForce
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.paper.data import FLEXIBLE_PANEL
from skfem_narrowgap.paper.flexible_panel import PANEL_BCS, panel_material, panel_system
from skfem_narrowgap.solvers.linalg import PIVOT_THRESHOLD

H0 = 10e-3  # m
FORCE_XY = (0.31, 0.17)  # m, off-centre (panel: |x| <= 0.8375, |y| <= 0.625)
BAND_HZ = (1.0, 40.0)


# ------------------------------------------------------------------------------- naive
def naive_transfer(mesh, f_hz: float, h0: float) -> tuple[complex, float, float]:
    """w / F at FORCE_XY (m/N) at one frequency, everything re-assembled; also the seconds
    spent assembling and solving."""
    t0 = time.perf_counter()
    om = 2 * np.pi * f_hz
    plate = Plate(mesh, panel_material())
    K, M = plate.stiffness(), plate.mass()
    gap = GapFE(mesh, h0=h0, open=("perimeter",))
    A = gap.system_matrix(om)
    C = gap.coupling_matrix(plate.basis)
    rho0 = gap.gas.density
    T = sp.bmat([[K - om**2 * M, -C.T], [-om**2 * rho0 * C, A]], format="csr")
    free_plate = plate.basis.complement_dofs(plate.dofs_for(PANEL_BCS))
    keep = np.concatenate([free_plate, plate.ndofs + gap.free_dofs])
    T = T[keep][:, keep]
    probe = plate.probes(np.array(FORCE_XY)[:, None])
    f = np.zeros(T.shape[0], dtype=complex)
    f[: len(free_plate)] = np.asarray(probe.todense()).ravel()[free_plate]
    t1 = time.perf_counter()
    x = spsolve(T, f)
    t2 = time.perf_counter()
    u = np.zeros(plate.ndofs, dtype=complex)
    u[free_plate] = x[: len(free_plate)]
    return complex((probe @ u)[0]), t1 - t0, t2 - t1


# ------------------------------------------------------------------------------- ordering
_MATS: dict = {}  # set before forking: the children read it (copy-on-write)

CONFIGS = [  # (label, scaled, permc_spec, package pivoting)
    ("COLAMD, unscaled, default pivoting (= spsolve)", False, "COLAMD", False),
    ("COLAMD, unscaled, SymmetricMode 0.1", False, "COLAMD", True),
    ("MMD_AT_PLUS_A, unscaled, default pivoting", False, "MMD_AT_PLUS_A", False),
    ("MMD_AT_PLUS_A, unscaled, SymmetricMode 0.1", False, "MMD_AT_PLUS_A", True),
    ("COLAMD, scaled, default pivoting", True, "COLAMD", False),
    (f"COLAMD, scaled, SymmetricMode {PIVOT_THRESHOLD:g}", True, "COLAMD", True),
    ("MMD_AT_PLUS_A, scaled, default pivoting", True, "MMD_AT_PLUS_A", False),
    (f"MMD_AT_PLUS_A, scaled, SymmetricMode {PIVOT_THRESHOLD:g} (package)", True,
     "MMD_AT_PLUS_A", True),
]


def _factor_child(queue, key: str, spec: str, package: bool, repeats: int) -> None:
    A, b = _MATS[key], _MATS["b"]
    kw = dict(diag_pivot_thresh=PIVOT_THRESHOLD, options={"SymmetricMode": True}) if package else {}
    best = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        lu = splu(A, permc_spec=spec, **kw)
        best = min(best, time.perf_counter() - t)
        if best > 5.0:  # a slow one is not repeated
            break
    x = lu.solve(b)
    queue.put((best, lu.L.nnz + lu.U.nnz, float(np.linalg.norm(A @ x - b) / np.linalg.norm(b))))


def time_factor(key: str, spec: str, package: bool, timeout: float, repeats: int):
    """(seconds, fill, relative residual) of one splu in a forked child, None on timeout."""
    ctx = mp.get_context("fork")
    queue = ctx.Queue()
    proc = ctx.Process(target=_factor_child, args=(queue, key, spec, package, repeats))
    proc.start()
    proc.join(timeout)
    if proc.is_alive():
        proc.terminate()
        proc.join()
        return None
    return queue.get() if proc.exitcode == 0 else None


def ordering_table(system, freqs_hz, timeout: float, repeats: int) -> None:
    print(f"\nOrdering alone: splu of the same prebuilt symmetric T(omega) (n = {system.n}, "
          f"nnz = {system.nnz}); time of the factorization, fill nnz(L+U), residual "
          f"|Ax-b|/|b| of the matrix factorized (A = T or D T D, b = ones); time limit "
          f"{timeout:g} s, best of {repeats}")
    timed_out: dict[str, float] = {}
    for f_hz in freqs_hz:
        T = system.matrix(2 * np.pi * f_hz).tocsc()
        d = 1.0 / np.sqrt(np.abs(T.diagonal()))
        _MATS.update(unscaled=T, scaled=(sp.diags(d) @ T @ sp.diags(d)).tocsc(),
                     b=np.ones(T.shape[0], dtype=complex))
        print(f"\n  f = {f_hz:.2f} Hz")
        print(f"  {'configuration':<52} {'factor s':>9} {'fill':>11} {'residual':>9} "
              f"{'vs spsolve':>10} {'vs COLAMD, same scaling+pivoting':>33}")
        results = {}
        for label, scaled, spec, package in CONFIGS:
            if label in timed_out:
                print(f"  {label:<52} {'skipped':>9}  (exceeded {timeout:g} s at "
                      f"{timed_out[label]:.2f} Hz)")
                continue
            r = time_factor("scaled" if scaled else "unscaled", spec, package, timeout,
                            repeats)
            results[(scaled, spec, package)] = r
            if r is None:
                timed_out[label] = f_hz
                print(f"  {label:<52} {'> ' + format(timeout, 'g'):>9}  (stopped)")
                continue
            base = results.get((False, "COLAMD", False))
            same = results.get((scaled, "COLAMD", package))
            vs0 = f"{base[0] / r[0]:.2f}x" if base else "—"
            vs1 = f"{same[0] / r[0]:.2f}x" if same and spec != "COLAMD" else "—"
            print(f"  {label:<52} {r[0]:9.3f} {r[1]:11d} {r[2]:9.1e} {vs0:>10} {vs1:>33}",
                  flush=True)
    _MATS.clear()


# ------------------------------------------------------------------------------- main
def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n-elements", type=int, default=64, help="elements per side (64)")
    ap.add_argument("--n-freq", type=int, default=200, help="frequencies in the band (200)")
    ap.add_argument("--h0-mm", type=float, default=H0 * 1e3, help="gap width, mm (10)")
    ap.add_argument("--naive-budget", type=float, default=300.0,
                    help="seconds the naive loop may take before it runs a subset (300)")
    ap.add_argument("--order-freqs", type=float, nargs="*", default=None,
                    help="frequencies (Hz) of the ordering table (default 3 in the band)")
    ap.add_argument("--order-timeout", type=float, default=60.0,
                    help="time limit per factorization in the ordering table, s (60)")
    ap.add_argument("--repeats", type=int, default=3, help="best of N factorizations (3)")
    ap.add_argument("--quick", action="store_true",
                    help="smoke run: 16 x 16, 10 frequencies, short limits")
    args = ap.parse_args(argv)
    if args.quick:
        args.n_elements, args.n_freq = 16, 10
        args.order_timeout = min(args.order_timeout, 20.0)
    n, nf, h0 = args.n_elements, args.n_freq, args.h0_mm * 1e-3
    freqs = np.linspace(*BAND_HZ, nf)
    print(__doc__.split("\n\n")[0])
    print(f"panel {n} x {n}, h0 = {h0 * 1e3:g} mm, unit force at {FORCE_XY} m, {nf} "
          f"frequencies {BAND_HZ[0]:g}-{BAND_HZ[1]:g} Hz")

    # ---- package
    t0 = time.perf_counter()
    system = panel_system(h0, n)
    t_setup = time.perf_counter() - t0
    probe = np.array(FORCE_XY)[:, None]
    res = system.harmonic_response(freqs, PointForce(FORCE_XY), plate_points=probe,
                                   fields=False)
    H_pkg = res.transfer()[:, 0]
    t_sweep = res.seconds
    print(f"\npackage: n = {system.n} unknowns, nnz(T) = {system.nnz}")
    print(f"  setup (panel_system: plate, gap, coupling, one pattern)  {t_setup:9.2f} s")
    print(f"  harmonic_response, {nf} frequencies                       {t_sweep:9.2f} s  "
          f"({t_sweep / nf:.3f} s per frequency)")
    print(f"  total                                                   "
          f"{t_setup + t_sweep:9.2f} s", flush=True)

    # ---- naive
    mesh = rectangle_mesh(FLEXIBLE_PANEL["lx"], FLEXIBLE_PANEL["ly"], n, n)
    first = naive_transfer(mesh, freqs[0], h0)
    t_first = first[1] + first[2]
    m = nf if t_first * nf <= args.naive_budget else \
        int(np.clip(args.naive_budget // t_first, 2, nf))
    idx = np.unique(np.round(np.linspace(0, nf - 1, m)).astype(int))
    H_naive = {0: first[0]}
    t_asm, t_solve = [first[1]], [first[2]]
    for k in idx:
        if k == 0:
            continue
        h, ta, ts = naive_transfer(mesh, freqs[k], h0)
        H_naive[k] = h
        t_asm.append(ta)
        t_solve.append(ts)
    done = sorted(H_naive)
    per = (sum(t_asm) + sum(t_solve)) / len(done)
    t_naive = per * nf
    subset = len(done) < nf
    print(f"\nnaive loop (re-assemble everything, spsolve defaults, paper's form (35)): "
          f"{len(done)} of {nf} frequencies run"
          + (f" (evenly spaced subset: {nf} would take ~{t_naive:.0f} s > budget "
             f"{args.naive_budget:g} s)" if subset else ""))
    print(f"  assembly per frequency (plate, gap, coupling, bmat, slicing)  "
          f"{np.mean(t_asm):8.3f} s")
    print(f"  spsolve per frequency                                          "
          f"{np.mean(t_solve):8.3f} s")
    print(f"  per frequency                                                  {per:8.3f} s")
    label = f"{nf} frequencies" + (" (extrapolated per frequency)" if subset else "")
    print(f"  {label:<62} {t_naive:8.1f} s")

    # ---- comparison
    Hp = H_pkg[done]
    Hn = np.array([H_naive[k] for k in done])
    rel = np.abs(Hn - Hp) / np.abs(Hp)
    kmax = done[int(np.argmax(rel))]
    peak = int(np.argmax(np.abs(H_pkg)))
    print(f"\nsame transfer function? |H| peak {abs(H_pkg[peak]):.4e} m/N at "
          f"{freqs[peak]:.2f} Hz; max |H_naive - H_pkg| / |H_pkg| over the {len(done)} "
          f"common frequencies = {rel.max():.2e} (at {freqs[kmax]:.2f} Hz), median "
          f"{np.median(rel):.1e}")
    # which one is off there: residual of the scaled system D T D y = D b (x = D y) for the
    # package's solution and for spsolve on the paper's form (the naive solve's matrix)
    om = 2 * np.pi * freqs[kmax]
    b = system.load_vector(PointForce(FORCE_XY), om)
    T = system.matrix(om)
    d = 1.0 / np.sqrt(np.abs(T.diagonal()))
    x_pkg = system.factorize(om).solve(b)
    x_naive = spsolve(system.matrix(om, form="paper"), b)

    def scaled_residual(x):
        return np.linalg.norm(d * (T @ x - b)) / np.linalg.norm(d * b)

    print(f"  at {freqs[kmax]:.2f} Hz, residual |D (T x - b)| / |D b| of the symmetrically "
          f"scaled system: package {scaled_residual(x_pkg):.1e}, spsolve on the paper's "
          f"form {scaled_residual(x_naive):.1e}")
    print(f"\nspeed-up: per frequency {per / (t_sweep / nf):.1f}x (naive {per:.3f} s vs "
          f"package {t_sweep / nf:.3f} s); whole sweep incl. setup "
          f"{t_naive / (t_setup + t_sweep):.1f}x (naive {t_naive:.1f} s"
          + (" extrapolated" if subset else "") + f" vs package {t_setup + t_sweep:.1f} s); "
          f"solve alone {np.mean(t_solve) / (t_sweep / nf):.1f}x")

    # ---- ordering alone
    of = args.order_freqs if args.order_freqs else \
        [float(np.round(x, 2)) for x in np.linspace(*BAND_HZ, 5)[[0, 2, 4]]]
    ordering_table(system, of, args.order_timeout, args.repeats)


if __name__ == "__main__":
    main()
