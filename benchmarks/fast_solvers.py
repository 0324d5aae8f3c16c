"""The goals of the fast solvers: reduced sweeps and modes on one factorization,
measured in LU units against their goals.

"LU units": the time of a call divided by the time of one ``panel.operator.factorize(omega)``
(a ``ScaledLU``: symmetric scaling by ``|diag T|^-1/2``, then SuperLU with
``MMD_AT_PLUS_A``, ``SymmetricMode``, ``PIVOT_THRESHOLD``) of the same operator,
timed in the same process and run (best of 3, at a real omega in the band of interest).

1. A user-sized custom mesh, ``meshes/holed_panel_tri.msh`` (its own extent, 0.98 x 0.98 m,
   with the cut-out of radius 0.05 m at (0.2, 0.1)): an aluminium plate (E = 70 GPa,
   nu = 0.33, t = 2 mm, rho = 2700 kg/m^3; Morley and Argyris) simply supported on the
   edges ``left`` and ``right``, over a 5 mm gap open on ``left``, ``right``, ``bottom``,
   ``top`` and ``hole``, ``air(101325 Pa)`` and ``air(10 kPa)``. Goals: ``coupled_modes(panel,
   3)`` <= 20 LU units, a 100-frequency ``harmonic_response`` (1-25 Hz, the first three
   modes) <= 15 LU units.
2. The flexible panel of section 4.4 at 64 x 64 (``panel_system(10e-3, 64)``), a point force
   at (0.31, 0.17) m, w there, 200 frequencies 1-40 Hz: the reduced sweep <= 6 LU units and
   its error <= 1e-8 at every frequency against a direct solve with 3 steps of iterative
   refinement; its speed-up over the direct sweep (``method="direct"``, timed on 20 of the
   frequencies and extrapolated per frequency).
3. The flexible panel at 128 x 128, 4 modes in a fresh subprocess: <= 3 LU units and a peak
   resident memory <= 1.5 GiB; each mode polished on the full problem by the per-mode
   Rayleigh iteration (``refine_eigenpair``, tol 1e-12): relative change of omega <= 1e-9.
4. ``narrowgap reproduce`` into a temporary directory, as a subprocess: wall time < 15 s.
5. Scaling with the mesh (n = 16, 32, 64, 128 per side): time and peak memory of a 50-frequency
   reduced sweep and of 4 modes, each in a fresh subprocess, with the exponent of a
   least-squares fit of log(time) against log(unknowns).

With ``NARROWGAP_LU=pardiso`` the solvers factor with MKL PARDISO (the optional extra) and
are timed against the same SuperLU yardstick.

Peak memory: the high-water mark of the child's resident memory read inside it right after
the solve (``VmHWM``: building and solving), and ``ru_maxrss`` of the whole child from
``os.wait4`` (with the LU timing and the polishing that follow). Each child is started by a
bare launcher interpreter, since Linux puts the RSS of the spawning process (here the parent,
after parts 1 and 2) into a child's ``ru_maxrss``. The BLAS libraries are limited to one
thread by the package itself inside every solver call (``solver_threads``), as a user gets
it: the script exports no thread variable (it prints those the environment has). Times are
wall-clock on a shared machine; nothing is asserted. Run:
``python benchmarks/fast_solvers.py [--quick] [--only 1,2,3,4,5]``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
HOLED_MESH = ROOT / "meshes" / "holed_panel_tri.msh"
FORCE_POINT = (0.31, 0.17)  # m, on the flexible panel
HOLED_POINT = (-0.2, 0.15)  # m, on the holed panel, away from the cut-out
F_REF_HZ = 20.5  # the LU yardstick of the flexible panel: the centre of 1-40 Hz
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


# ------------------------------------------------------------------------------ helpers
def lu_seconds(panel, omega: complex, repeats: int = 3) -> tuple[float, int]:
    """Best of ``repeats`` times of ``panel.operator.factorize(omega)`` with SuperLU (the
    yardstick, whichever backend the solvers use: ``NARROWGAP_LU=pardiso`` times the
    solvers on PARDISO against this same SuperLU LU), and its fill."""
    from skfem_narrowgap.solvers.linalg import lu_backend, set_lu_backend

    backend = lu_backend()
    set_lu_backend("superlu")
    best, fill = np.inf, 0
    try:
        for _ in range(repeats):
            t0 = time.perf_counter()
            lu = panel.operator.factorize(omega)
            best = min(best, time.perf_counter() - t0)
            fill = lu.fill
            del lu
    finally:
        set_lu_backend(backend)
    return best, fill


def maxrss_mib() -> float:
    """The high-water mark of this process's resident memory, MiB: ``VmHWM`` of its own
    address space (``/proc/self/status``), else ``ru_maxrss`` (which on Linux also holds the
    RSS of the process it was spawned from)."""
    try:
        with open("/proc/self/status") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def met(value: float, goal: float, strict: bool = False) -> str:
    ok = value < goal if strict else value <= goal
    return "met" if ok else "NOT MET"


def goal_line(label: str, value: str, goal: str, verdict: str) -> None:
    print(f"    {label:<46} {value:>14}   goal {goal:<10} {verdict}")


def thread_report() -> None:
    from skfem_narrowgap.solvers.linalg import lu_backend

    print(f"factorization of the solvers: {lu_backend()} (NARROWGAP_LU); the LU yardstick: "
          "SuperLU")
    print("BLAS thread variables in the environment: "
          + (", ".join(f"{v}={os.environ[v]}" for v in THREAD_VARS if v in os.environ)
             or "none (the package limits its own threads)"))
    import scipy.sparse.linalg  # noqa: F401 (load the libraries the solvers use)

    import skfem_narrowgap  # noqa: F401
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        print("threadpoolctl not installed: check of the loaded thread pools skipped")
        return
    info = threadpool_info()
    print("threadpoolctl: " + ("; ".join(
        f"{d.get('internal_api')} ({Path(d.get('filepath', '')).name}) "
        f"{d.get('num_threads')} thread(s)" for d in info) or "no thread pool loaded"))


#: Runs argv[1:] and prints its peak RSS (KiB, wait4). A child spawned by this script directly
#: would not do: Linux carries the high-water RSS of the spawning process into the child's
#: ``ru_maxrss`` at exec, so a child of a parent holding 1 GiB reports >= 1 GiB however little
#: it uses. The launcher is a bare interpreter (about 10 MiB) and its child starts clean.
LAUNCHER = ("import os, subprocess, sys\n"
            "p = subprocess.Popen(sys.argv[1:])\n"
            "_, status, usage = os.wait4(p.pid, 0)\n"
            "print('PEAK_KIB', usage.ru_maxrss, flush=True)\n"
            "sys.exit(os.waitstatus_to_exitcode(status))\n")


def run_child(spec: dict) -> dict:
    """``spec`` in a fresh interpreter (started by :data:`LAUNCHER`): its JSON result, wall
    time and peak RSS (wait4)."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", LAUNCHER, sys.executable, __file__, "--child",
                           json.dumps(spec)], stdout=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"child {spec} failed ({proc.returncode}):\n{proc.stdout}")
    lines = proc.stdout.splitlines()
    line = next(ln for ln in lines if ln.startswith("RESULT "))
    peak = next(int(ln.split()[1]) for ln in lines if ln.startswith("PEAK_KIB "))
    out = json.loads(line[len("RESULT "):])
    out.update(wall=wall, child_peak_mib=peak / 1024)
    return out


# ------------------------------------------------------------------------------ children
def child(spec: dict) -> None:
    """In the subprocess: build the flexible panel, solve, time the LU, print JSON."""
    from skfem_narrowgap import PointForce, coupled_modes
    from skfem_narrowgap.paper.flexible_panel import panel_system
    from skfem_narrowgap.solvers.nep import refine_eigenpair

    base = maxrss_mib()
    t0 = time.perf_counter()
    panel = panel_system(10e-3, spec["n"])
    t_build = time.perf_counter() - t0
    build_peak = maxrss_mib()
    out = dict(n=spec["n"], unknowns=int(panel.n), nnz=int(panel.nnz), t_build=t_build,
               base_mib=base, build_peak_mib=build_peak)
    if spec["kind"] == "sweep":
        f = np.linspace(1.0, 40.0, spec["n_freq"])
        t0 = time.perf_counter()
        r = panel.harmonic_response(f, PointForce(FORCE_POINT), plate_points=[FORCE_POINT],
                                    fields=False, method="rom")
        out.update(t_solve=time.perf_counter() - t0, peak_mib=maxrss_mib(),
                   factorizations=int(r.factorizations), method=r.method,
                   max_estimate=float(np.max(r.error_estimate)))
    else:
        t0 = time.perf_counter()
        m = coupled_modes(panel, spec["n_modes"])
        out.update(t_solve=time.perf_counter() - t0, peak_mib=maxrss_mib(),
                   f_hz=m.frequency_hz.tolist(), xi=m.damping_ratio.tolist(),
                   its=np.asarray(m.iterations).tolist())
    out["t_lu"], out["lu_fill"] = lu_seconds(panel, 2 * np.pi * F_REF_HZ)
    if spec.get("polish"):
        rows = []
        for k in range(len(m.omega)):
            x0 = panel.join([s[:, k] for s in m.plate_shapes], m.pressure_shapes[:, k])
            t0 = time.perf_counter()
            om, _, its, change = refine_eigenpair(panel.operator, complex(m.omega[k]), x0,
                                                  1e-12, 20)
            rows.append(dict(om=[om.real, om.imag], its=int(its), change=float(change),
                             seconds=time.perf_counter() - t0))
        out["polished"] = rows
        out["omega"] = [[complex(w).real, complex(w).imag] for w in m.omega]
    print("RESULT " + json.dumps(out), flush=True)


# ------------------------------------------------------------------------------ goal 1
def part1(quick: bool) -> None:
    from skfem import ElementTriArgyris, ElementTriMorley

    from skfem_narrowgap import (
        CoupledPanel,
        GapFE,
        Plate,
        PlateMaterial,
        PointForce,
        air,
        coupled_modes,
        load_mesh,
    )

    print("\n1. user-sized custom mesh: meshes/holed_panel_tri.msh")
    mesh = load_mesh(HOLED_MESH)
    lo, hi = mesh.p.min(axis=1), mesh.p.max(axis=1)
    ext = hi - lo
    print(f"   mesh extent {ext[0]:.3g} x {ext[1]:.3g} m ([{lo[0]:.3g}, {hi[0]:.3g}] x "
          f"[{lo[1]:.3g}, {hi[1]:.3g}]), {mesh.nelements} triangles, {mesh.nvertices} "
          f"vertices, boundaries {sorted(mesh.boundaries)}")
    print("   (the brief's 0.6 x 0.4 m is not this mesh's size: the mesh is used as it is)")
    print("   aluminium E = 70 GPa, nu = 0.33, t = 2 mm, rho = 2700 kg/m^3; plate simply "
          "supported on left, right; 5 mm gap open on left, right, bottom, top, hole")
    print(f"   point force and w at {HOLED_POINT} m; sweep 100 frequencies 1-25 Hz; LU yardstick "
          "at 13 Hz")
    material = PlateMaterial.isotropic(70e9, 0.33, 2e-3, 2700.0)
    bcs = {"left": "simply_supported", "right": "simply_supported"}
    open_edges = ("left", "right", "bottom", "top", "hole")
    f = np.linspace(1.0, 25.0, 100)
    elements = [ElementTriMorley] if quick else [ElementTriMorley, ElementTriArgyris]
    pressures = [101325.0] if quick else [101325.0, 10e3]
    rows = []
    for element in elements:
        t0 = time.perf_counter()
        plate = Plate(mesh, material, element=element)
        t_plate = time.perf_counter() - t0
        for p0 in pressures:
            t0 = time.perf_counter()
            gap = GapFE(mesh, h0=5e-3, gas=air(pressure=p0), open=open_edges)
            panel = CoupledPanel(plate, bcs, gap)
            t_build = t_plate + time.perf_counter() - t0
            t0 = time.perf_counter()
            modes = coupled_modes(panel, 3)
            t_modes = time.perf_counter() - t0
            t0 = time.perf_counter()
            r = panel.harmonic_response(f, PointForce(HOLED_POINT), plate_points=[HOLED_POINT],
                                        fields=False)
            t_sweep = time.perf_counter() - t0
            t_lu, fill = lu_seconds(panel, 2 * np.pi * 13.0)
            rows.append(dict(element=element.__name__.replace("ElementTri", ""), p0=p0,
                             n=panel.n, nnz=panel.nnz, fill=fill, t_build=t_build,
                             t_modes=t_modes, t_sweep=t_sweep, t_lu=t_lu, modes=modes, r=r))
    for row in rows:
        m, r = row["modes"], row["r"]
        print(f"\n   {row['element']} plate, air at {row['p0']:g} Pa: {row['n']} unknowns, "
              f"nnz(T) {row['nnz']}, LU fill {row['fill']}, build {row['t_build']:.2f} s, "
              f"one LU {row['t_lu'] * 1e3:.1f} ms")
        print("     modes: " + ", ".join(f"{fk:.3f} Hz (xi {100 * xk:.2f} %)" for fk, xk
                                         in zip(m.frequency_hz, m.damping_ratio, strict=True))
              + f"; full-problem iterations {np.asarray(m.iterations).tolist()}")
        print(f"     sweep: method {r.method}, {r.factorizations} factorizations, largest "
              f"error estimate {np.max(r.error_estimate):.1e}")
        u_modes, u_sweep = row["t_modes"] / row["t_lu"], row["t_sweep"] / row["t_lu"]
        goal_line(f"3 modes ({row['t_modes']:.2f} s), LU units", f"{u_modes:.1f}", "<= 20",
                  met(u_modes, 20))
        goal_line(f"100-frequency sweep ({row['t_sweep']:.2f} s), LU units", f"{u_sweep:.1f}",
                  "<= 15", met(u_sweep, 15))


# ------------------------------------------------------------------------------ goal 2
def part2(quick: bool) -> None:
    from skfem_narrowgap import PointForce
    from skfem_narrowgap.paper.flexible_panel import panel_system

    n = 8 if quick else 64
    print(f"\n2. flexible panel {n} x {n} (panel_system(10e-3, {n})), point force and w at "
          f"{FORCE_POINT} m, 200 frequencies 1-40 Hz")
    t0 = time.perf_counter()
    panel = panel_system(10e-3, n)
    t_build = time.perf_counter() - t0
    load = PointForce(FORCE_POINT)
    f = np.linspace(1.0, 40.0, 200)
    t_lu, fill = lu_seconds(panel, 2 * np.pi * F_REF_HZ)
    print(f"   {panel.n} unknowns, nnz(T) {panel.nnz}, build {t_build:.2f} s; one LU at "
          f"{F_REF_HZ} Hz {t_lu:.3f} s (best of 3, fill {fill})")
    t0 = time.perf_counter()
    r = panel.harmonic_response(f, load, plate_points=[FORCE_POINT], fields=False,
                                method="rom")
    t_rom = time.perf_counter() - t0
    subset = np.arange(0, f.size, 10)
    t0 = time.perf_counter()
    rd = panel.harmonic_response(f[subset], load, plate_points=[FORCE_POINT], fields=False,
                                 method="direct")
    t_direct_sub = time.perf_counter() - t0
    t_direct = t_direct_sub / subset.size * f.size

    # the reference: a direct solve with 3 steps of iterative refinement at every frequency
    probe = panel.plates[0].probes([FORCE_POINT])
    w_ref = np.empty(f.size, dtype=complex)
    res_ref = np.empty(f.size)
    t0 = time.perf_counter()
    for i, fi in enumerate(f):
        om = 2 * np.pi * fi
        T = panel.operator.matrix(om)
        b = panel.load_vector(load, om)
        lu = panel.operator.factorize(om)
        x = lu.solve(b)
        for _ in range(3):
            x += lu.solve(b - T @ x)
        del lu
        d = 1.0 / np.sqrt(np.abs(T.diagonal()))
        res_ref[i] = np.linalg.norm(d * (b - T @ x)) / np.linalg.norm(d * b)
        w_ref[i] = (probe @ panel.split(x)[0][0])[0]
    t_ref = time.perf_counter() - t0
    w_rom = r.w[0][:, 0]
    err = np.abs(w_rom - w_ref) / np.abs(w_ref)
    est = np.asarray(r.error_estimate)
    err_direct = np.abs(rd.w[0][:, 0] - w_ref[subset]) / np.abs(w_ref[subset])
    u_rom = t_rom / t_lu
    print(f"   reduced sweep: {t_rom:.2f} s, {r.factorizations} factorizations, method "
          f"{r.method}")
    print(f"   direct sweep: {t_direct_sub:.2f} s for {subset.size} of the frequencies "
          f"(every 10th), extrapolated per frequency to {f.size}: {t_direct:.1f} s")
    print(f"   reference (LU + 3 refinement steps, all {f.size} frequencies): {t_ref:.1f} s; "
          f"unrefined direct sweep against it: largest error {err_direct.max():.1e}")
    print(f"   scaled residual |D (b - T x)| / |D b| of the reference: largest "
          f"{res_ref.max():.1e} (refinement in double precision stops at the round-off of "
          "T x)")
    print(f"   error estimate >= error at {np.sum(est >= err)} of {f.size} frequencies "
          f"(largest error / its estimate: {err[np.argmax(err)] / est[np.argmax(err)]:.2f})")
    goal_line("reduced sweep, LU units", f"{u_rom:.1f}", "<= 6", met(u_rom, 6))
    goal_line("largest error against the reference", f"{err.max():.1e}", "<= 1e-8",
              met(err.max(), 1e-8))
    goal_line(f"frequencies with error > 1e-8 (of {f.size})", f"{np.sum(err > 1e-8)}", "0",
              met(np.sum(err > 1e-8), 0))
    print(f"    {'largest error estimate':<46} {est.max():>14.1e}")
    print(f"    {'speed-up over the direct sweep (extrapolated)':<46} "
          f"{t_direct / t_rom:>13.1f}x")


# ------------------------------------------------------------------------------ goal 3
def part3(quick: bool) -> None:
    n = 16 if quick else 128
    print(f"\n3. flexible panel {n} x {n}, coupled_modes(panel, 4) in a fresh subprocess, "
          "each mode polished by refine_eigenpair(tol 1e-12, 20 iterations)")
    r = run_child(dict(kind="modes", n=n, n_modes=4, polish=True))
    u = r["t_solve"] / r["t_lu"]
    print(f"   {r['unknowns']} unknowns, nnz(T) {r['nnz']}, build {r['t_build']:.2f} s, "
          f"modes {r['t_solve']:.2f} s, one LU at {F_REF_HZ} Hz {r['t_lu']:.2f} s (best of 3, "
          f"fill {r['lu_fill']}); child wall time {r['wall']:.1f} s")
    print(f"   resident memory: {r['base_mib']:.0f} MiB after the imports, "
          f"{r['build_peak_mib']:.0f} MiB peak after the build, {r['peak_mib']:.0f} MiB peak "
          f"after the modes; whole child (wait4, with the LU timing and the polishing) "
          f"{r['child_peak_mib']:.0f} MiB")
    print(f"   {'mode':>4} {'f Hz':>10} {'xi %':>7} {'its':>4} {'polished f Hz':>14} "
          f"{'|dw|/|w|':>9} {'d|w|/|w|':>9} {'pol. its':>8} {'pol. s':>7}")
    worst = 0.0
    for k, p in enumerate(r["polished"]):
        om = complex(*r["omega"][k])
        om_p = complex(*p["om"])
        rel = abs(om_p - om) / abs(om_p)
        rel_f = abs(abs(om_p) - abs(om)) / abs(om_p)
        worst = max(worst, rel)
        print(f"   {k + 1:4d} {r['f_hz'][k]:10.5f} {100 * r['xi'][k]:7.3f} {r['its'][k]:4d} "
              f"{abs(om_p) / (2 * np.pi):14.5f} {rel:9.1e} {rel_f:9.1e} {p['its']:8d} "
              f"{p['seconds']:7.2f}")
    goal_line("4 modes, LU units", f"{u:.2f}", "<= 3", met(u, 3))
    goal_line("peak memory, build + modes (MiB)", f"{r['peak_mib']:.0f}", "<= 1536",
              met(r["peak_mib"], 1536))
    goal_line("peak memory, whole child (wait4, MiB)", f"{r['child_peak_mib']:.0f}",
              "<= 1536", met(r["child_peak_mib"], 1536))
    goal_line("largest |omega_polished - omega| / |omega|", f"{worst:.1e}", "<= 1e-9",
              met(worst, 1e-9))


# ------------------------------------------------------------------------------ goal 4
def part4(quick: bool) -> None:
    exe = Path(sys.executable).with_name("narrowgap")
    cmd = [str(exe)] if exe.exists() else (
        [shutil.which("narrowgap")] if shutil.which("narrowgap")
        else [sys.executable, "-m", "skfem_narrowgap.cli"])
    extra = ["--n-sweep", "2"] if quick else []
    print(f"\n4. narrowgap reproduce ({' '.join(cmd)} reproduce --out <tmp> --quiet"
          f"{' ' + ' '.join(extra) if extra else ''}) as a subprocess"
          + (" (--quick: 2 gap widths in the model curves instead of 30)" if quick else ""))
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, "-c", LAUNCHER, *cmd, "reproduce", "--out",
                               str(Path(tmp) / "out"), "--quiet", *extra],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        wall = time.perf_counter() - t0
        code = proc.returncode
        files = sorted(p.name for p in (Path(tmp) / "out").glob("*"))
    output = "\n".join(ln for ln in proc.stdout.splitlines() if not ln.startswith("PEAK_KIB "))
    peak = [int(ln.split()[1]) for ln in proc.stdout.splitlines() if ln.startswith("PEAK_KIB ")]
    if code != 0:
        print(f"   FAILED (exit code {code}):\n{output}")
        return
    print(f"   exit code 0, {len(files)} files written, peak memory {peak[0] / 1024:.0f} MiB "
          "(wait4); the wall time includes the interpreter start and the imports")
    goal_line("wall time (s)", f"{wall:.1f}", "< 15",
              "n/a (shortened run)" if quick else met(wall, 15, strict=True))


# ------------------------------------------------------------------------------ goal 5
def fit(x, y) -> float:
    """Slope of log(y) against log(x); nan for fewer than two points or y <= 0."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if len(x) < 2 or np.any(y <= 0):
        return float("nan")
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def part5(quick: bool) -> None:
    sizes = [8, 16] if quick else [16, 32, 64, 128]
    n_freq = 50
    print(f"\n5. scaling: flexible panel n x n, a {n_freq}-frequency reduced sweep (1-40 Hz) and "
          "4 modes, each in a fresh subprocess")
    sweeps, modes = [], []
    for n in sizes:
        sweeps.append(run_child(dict(kind="sweep", n=n, n_freq=n_freq)))
        modes.append(run_child(dict(kind="modes", n=n, n_modes=4)))
        print(f"   done: {n} x {n} ({sweeps[-1]['wall']:.1f} s + {modes[-1]['wall']:.1f} s)",
              flush=True)
    print("\n   peak: high-water mark after the solve (build + solve); child: the whole "
          "subprocess (wait4), with the LU timing; LU: one factorization, best of 3")
    print(f"   {'n':>5} {'unknowns':>9} {'nnz(T)':>9} {'build s':>8} {'LU s':>7} | "
          f"{'sweep s':>8} {'LU u.':>6} {'facts':>5} {'peak MiB':>9} {'child MiB':>9} | "
          f"{'modes s':>8} {'LU u.':>6} {'peak MiB':>9} {'child MiB':>9}")
    for s, m in zip(sweeps, modes, strict=True):
        print(f"   {s['n']:>5} {s['unknowns']:9d} {s['nnz']:9d} {s['t_build']:8.2f} "
              f"{s['t_lu']:7.3f} | {s['t_solve']:8.2f} {s['t_solve'] / s['t_lu']:6.1f} "
              f"{s['factorizations']:5d} {s['peak_mib']:9.0f} {s['child_peak_mib']:9.0f} | "
              f"{m['t_solve']:8.2f} {m['t_solve'] / m['t_lu']:6.1f} {m['peak_mib']:9.0f} "
              f"{m['child_peak_mib']:9.0f}")
    N = np.array([s["unknowns"] for s in sweeps], dtype=float)
    cols = {
        "build": [s["t_build"] for s in sweeps],
        "LU": [s["t_lu"] for s in sweeps],
        "sweep": [s["t_solve"] for s in sweeps],
        "modes": [m["t_solve"] for m in modes],
        "sweep peak - base (memory)": [s["peak_mib"] - s["base_mib"] for s in sweeps],
        "modes peak - base (memory)": [m["peak_mib"] - m["base_mib"] for m in modes],
    }
    print("\n   fitted exponent p of (time or memory) ~ unknowns^p (np.polyfit of the logs)")
    print(f"   {'quantity':<28} {'all sizes':>10} {'two largest':>12}")
    for name, y in cols.items():
        print(f"   {name:<28} {fit(N, y):10.2f} {fit(N[-2:], y[-2:]):12.2f}")


# ------------------------------------------------------------------------------ main
def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="smoke run: small sizes (part 4 only with --only 4, then shortened)")
    ap.add_argument("--only", default="1,2,3,4,5", help="parts to run, e.g. 1,3 (all)")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child(json.loads(args.child))
        return
    parts = sorted({int(p) for p in args.only.split(",") if p.strip()})
    if any(p not in range(1, 6) for p in parts):
        ap.error(f"--only takes parts 1-5, got {args.only!r}")
    if args.quick and 4 in parts and args.only == ap.get_default("only"):
        parts.remove(4)  # reproduce takes far more than a smoke run; ask for it with --only 4
    print(__doc__.split("\n\n")[0].replace("\n", " "))
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, {os.cpu_count()} cores, "
          f"{'--quick, ' if args.quick else ''}parts {parts}")
    thread_report()
    if args.quick and 4 not in parts and args.only == ap.get_default("only"):
        print("(--quick: part 4, narrowgap reproduce, skipped; run it with --quick --only 4)")
    t0 = time.perf_counter()
    runners = {1: part1, 2: part2, 3: part3, 4: part4, 5: part5}
    for p in parts:
        runners[p](args.quick)
        sys.stdout.flush()
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
