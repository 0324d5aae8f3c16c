"""BLAS threads and a busy machine: the package's default against BLAS threads 1 and against
the BLAS libraries' own default, idle and with another program computing.

Each case runs in a fresh process (thread settings are read when numpy loads):

* ``package default``: no thread variable exported (what a user has); the package runs its
  solvers with one BLAS thread (``skfem_narrowgap.solvers.threads``);
* ``BLAS default``: ``NARROWGAP_BLAS_THREADS=none``, the libraries' own thread count (one per
  core: what the package did before it kept its own threads);
* ``threads 1``: ``OPENBLAS_NUM_THREADS=1`` exported (the benchmarks' habit).

The work: 3 coupled modes of the flexible panel on a 24 x 24 BFS mesh (about 3 000 unknowns)
and a 100-frequency direct sweep of its harmonic response, each timed as the best of 3, and
a GEVS random vibration of it, 20-500 Hz to 1 % (reduced models: dense kernels), timed once; beside
one single-threaded sparse LU of the same coupled operator timed in the same process (the
yardstick of a noisy machine). "busy" runs a pure-Python loop on one core meanwhile.

Usage: ``python benchmarks/blas_threads.py [--n 24] [--repeats 3]``. Prints a table of seconds
and LU units, and the ratio of each case to ``threads 1`` (goal: the package default within
1.3x of threads 1 on a busy machine).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

CHILD = r"""
import json, sys, time, warnings
import numpy as np
from threadpoolctl import threadpool_limits
warnings.simplefilter("ignore")
from skfem_narrowgap import coupled_modes
from skfem_narrowgap.coupled.loads import PointForce
from skfem_narrowgap.paper.flexible_panel import panel_system
from skfem_narrowgap.solvers.linalg import ScaledLU
n, repeats = int(sys.argv[1]), int(sys.argv[2])
system = panel_system(3e-3, n)
op = system.operator
A = op.matrix(2 * np.pi * 10.0)

def best(f):
    out = []
    for _ in range(repeats):
        t = time.perf_counter(); f(); out.append(time.perf_counter() - t)
    return min(out)

with threadpool_limits(1):  # the yardstick: the same single-threaded LU in every case
    lu = best(lambda: ScaledLU(A.tocsc()))
modes = best(lambda: coupled_modes(system.with_gap_parameters(h0=3e-3), 3))
f = np.linspace(2.0, 40.0, 100)
sweep = best(lambda: system.harmonic_response(f, PointForce((0.0, 0.0), 1.0),
                                              method="direct", fields=False))
from skfem_narrowgap.launch.spectra import GEVS_COMPONENT_QUALIFICATION
from skfem_narrowgap.launch.vibration import random_vibration
t = time.perf_counter()  # once: the reduced model's dense kernels, where threads matter most
random_vibration(system, GEVS_COMPONENT_QUALIFICATION, points=[(0.0, 0.0)], tol=1e-2,
                 band=(20.0, 500.0))
rand = time.perf_counter() - t
print(json.dumps({"lu": lu, "modes": modes, "sweep": sweep, "random": rand,
                  "unknowns": A.shape[0]}))
"""

CASES = {
    "package default": {},
    "BLAS default": {"NARROWGAP_BLAS_THREADS": "none"},
    "threads 1": {"OPENBLAS_NUM_THREADS": "1"},
}
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                    "BLIS_NUM_THREADS", "NARROWGAP_BLAS_THREADS")


def run_case(extra: dict, n: int, repeats: int) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in THREAD_VARIABLES}
    env.update(extra)
    out = subprocess.run([sys.executable, "-c", CHILD, str(n), str(repeats)], env=env,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=24, help="elements per side")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    results = {}
    for load in ("idle", "busy"):
        busy = None
        if load == "busy":
            busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
            time.sleep(0.5)
        try:
            for name, extra in CASES.items():
                results[(load, name)] = run_case(extra, args.n, args.repeats)
        finally:
            if busy is not None:
                busy.kill()
    unknowns = next(iter(results.values()))["unknowns"]
    print(f"flexible panel {args.n} x {args.n} (BFS), {unknowns} unknowns; best of "
          f"{args.repeats}; LU unit = one scaled SuperLU of the coupled operator, same process")
    print(f"{'machine':6} {'case':16} {'LU s':>7} {'3 modes s':>10} {'(LU)':>7} "
          f"{'sweep s':>8} {'(LU)':>7} {'random s':>9} {'(LU)':>7} {'modes/thr1':>10} "
          f"{'sweep/thr1':>10} {'random/thr1':>11}")
    for (load, name), r in results.items():
        ref = results[(load, "threads 1")]
        print(f"{load:6} {name:16} {r['lu']:7.3f} {r['modes']:10.3f} "
              f"{r['modes'] / r['lu']:7.1f} {r['sweep']:8.3f} {r['sweep'] / r['lu']:7.1f} "
              f"{r['random']:9.3f} {r['random'] / r['lu']:7.1f} "
              f"{r['modes'] / ref['modes']:10.2f} {r['sweep'] / ref['sweep']:10.2f} "
              f"{r['random'] / ref['random']:11.2f}")
    worst = max(results[("busy", "package default")][k] / results[("busy", "threads 1")][k]
                for k in ("modes", "sweep", "random"))
    print(f"busy machine, package default / threads 1: worst {worst:.2f} (goal <= 1.3)")


if __name__ == "__main__":
    main()
