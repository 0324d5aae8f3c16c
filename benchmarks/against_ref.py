"""This tree against an earlier revision, side by side: is a change slower where users wait?

The same workloads run on this checkout and on a git revision (``--ref``, checked out into a
temporary worktree), each in a fresh Python subprocess with ``PYTHONPATH`` pointing at its
tree, the two alternating (A B A B ...) ``--repeats`` times so that a busy machine slows
both alike. Each child also times one symmetric-scaled sparse LU of the same operator (the
package's ``operator.factorize`` at 10 Hz, best of three): every time is printed in seconds
and in those LU units, and the ratio this tree / ref of the median LU units.

Workloads:

* ``panel n``: the flexible panel of section 4.4 (``panel_system(10 mm, n)``: BFS plate, Q1
  gap, n x n): build; ``coupled_modes(system, 4)``; ``harmonic_response`` of 200
  frequencies, 1-40 Hz, by the reduced sweep (``method="rom"``, tol 1e-8);
* ``stack``: three of those panels 8 x 8 on four rigid hold-downs over three 5 mm gaps,
  loss factor 0.02: build; ``coupled_modes(stack, 3)``; a 100-frequency reduced base-motion
  sweep with the hold-down forces.

BLAS threads are 1 in the children (both trees alike). Nothing is asserted.
Run: ``python benchmarks/against_ref.py [--ref e3e03d3] [--n 32] [--repeats 3]``.
"""

from __future__ import annotations

import os

os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _lu_unit(system) -> float:
    """Best of three: one scaled sparse LU of the operator at 10 Hz, s."""
    import numpy as np

    best = np.inf
    for _ in range(3):
        t = time.perf_counter()
        system.operator.factorize(2 * np.pi * 10.0)
        best = min(best, time.perf_counter() - t)
    return best


def child(workload: str, n: int) -> None:
    """Run one workload in this process and print one JSON line of times (s)."""
    import numpy as np

    from skfem_narrowgap import (
        BaseMotion,
        GapFE,
        HoldDowns,
        PanelStack,
        Plate,
        PointForce,
        coupled_modes,
        rectangle_mesh,
    )
    from skfem_narrowgap.paper.flexible_panel import panel_material, panel_system

    out = {}
    t = time.perf_counter()
    if workload == "panel":
        system = panel_system(10e-3, n)
    else:
        lx, ly = 0.8375, 0.625
        mesh = rectangle_mesh(lx, ly, 8, 8)
        plates = [Plate(mesh, panel_material()) for _ in range(3)]
        system = PanelStack(plates, None, [GapFE(mesh, h0=5e-3) for _ in range(3)],
                            hold_downs=HoldDowns([(-lx, -ly), (lx, -ly), (lx, ly), (-lx, ly)]),
                            loss_factor=0.02)
    out["build"] = time.perf_counter() - t
    out["lu"] = _lu_unit(system)
    t = time.perf_counter()
    modes = coupled_modes(system, 4 if workload == "panel" else 3)
    out["modes"] = time.perf_counter() - t
    t = time.perf_counter()
    if workload == "panel":
        r = system.harmonic_response(np.linspace(1.0, 40.0, 200), PointForce((0.31, 0.17)),
                                     plate_points=[(0.31, 0.17)], fields=False, method="rom")
    else:
        r = system.harmonic_response(np.linspace(1.0, 40.0, 100), BaseMotion(1.0),
                                     plate_points=[[(0.0, 0.0)]] * 3, fields=False,
                                     method="rom", hold_down_forces=True)
    out["sweep"] = time.perf_counter() - t
    out["n"] = system.n
    out["f_hz"] = [float(f) for f in modes.frequency_hz]
    out["h0"] = complex(r.transfer()[0, 0]).real
    print(json.dumps(out))


def run(tree: Path, workload: str, n: int) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree))
    res = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", workload,
                          str(n)], env=env, capture_output=True, text=True, check=True,
                         cwd=tempfile.gettempdir())
    return json.loads(res.stdout.strip().splitlines()[-1])


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ref", default="e3e03d3", help="git revision to compare with")
    ap.add_argument("--n", type=int, default=32, help="panel mesh, n x n (32)")
    ap.add_argument("--repeats", type=int, default=3, help="runs of each tree (3)")
    ap.add_argument("--child", nargs=2, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child(args.child[0], int(args.child[1]))
        return
    with tempfile.TemporaryDirectory() as tmp:
        ref_tree = Path(tmp) / "ref"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(ref_tree),
                        args.ref], check=True, capture_output=True)
        try:
            for workload in ("panel", "stack"):
                runs = {"this tree": [], args.ref: []}
                for _ in range(args.repeats):
                    runs["this tree"].append(run(ROOT, workload, args.n))
                    runs[args.ref].append(run(ref_tree, workload, args.n))
                _report(workload, args.n, runs)
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                            str(ref_tree)], check=False, capture_output=True)


def _report(workload: str, n: int, runs: dict) -> None:
    name = f"panel {n} x {n}" if workload == "panel" else "stack of three 8 x 8 panels"
    first = next(iter(runs.values()))[0]
    print(f"\n{name}: {first['n']} unknowns; first modes {first['f_hz']} Hz")
    print(f"{'':>10} {'tree':>12} {'LU (ms)':>8} " + " ".join(
        f"{k + ' s':>9} {k + ' LU':>9}" for k in ("build", "modes", "sweep")))
    med = {}
    for tree, rs in runs.items():
        lu = statistics.median(r["lu"] for r in rs)
        row = {k: statistics.median(r[k] / r["lu"] for r in rs) for k in ("build", "modes",
                                                                           "sweep")}
        med[tree] = row
        secs = {k: statistics.median(r[k] for r in rs) for k in row}
        print(f"{'':>10} {tree:>12} {1e3 * lu:8.1f} " + " ".join(
            f"{secs[k]:9.2f} {row[k]:9.1f}" for k in row))
    a, b = med.values()
    print(f"{'':>10} {'ratio':>12} {'':>8} " + " ".join(
        f"{'':>9} {a[k] / b[k]:9.2f}" for k in a) + "   (this tree / ref, LU units)")
    same = all(abs(r["h0"] - runs[list(runs)[1]][0]["h0"]) <= 1e-9 * abs(r["h0"])
               for r in runs["this tree"])
    print(f"{'':>10} the same receptance at 1 Hz in both trees: {same}")


if __name__ == "__main__":
    main()
