"""``narrowgap reproduce`` end to end: wall and CPU time against the goal of 15 s on two cores.

Each run is the command a user types, ``narrowgap reproduce --out DIR --workers 2``, in a fresh
process with the default environment (no BLAS thread variable exported: the command keeps its
own threads), into a new temporary directory. Wall time is measured around the process, CPU
time (user + system) from the resource usage of the process and its worker process. The
progress lines give the time at the end of each stage (stages 4-6 run on the worker process
and are reported when the tables are done, so only stages 1-3 and the writing end there).

Whether the machine was idle: the CPU time the other processes used during each run (from
``/proc/stat``, Linux; not printed elsewhere), printed beside it; a run is idle when that is
well below its wall time.

The yardstick, timed in this process before and after the runs: one single-threaded
symmetric-scaled SuperLU factorization (``ScaledLU``) of a fixed operator, the flexible panel of
section 4.4 on a 16 x 16 BFS mesh at 3 mm and 10 Hz (an LU unit); a machine that is busy or
slower shows in it.

Usage: ``python benchmarks/reproduce_speed.py [--runs 3] [--workers 2]``. Prints each run's
wall and CPU seconds and its stage ends, then the minimum and median of wall and CPU time
against the goal, in seconds and in LU units. Run it on an otherwise idle machine: the goal
is stated for one.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import shutil
import statistics
import subprocess
import tempfile
import time

GOAL_S = 15.0  # narrowgap reproduce on two cores, idle machine (issue 21)
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                    "BLIS_NUM_THREADS", "NARROWGAP_BLAS_THREADS")
#: A stage's end in the progress lines: "narrowgap reproduce: 3/7, 12.4 s".
STAGE_END = re.compile(r"narrowgap reproduce: (\d+)/(\d+), ([0-9.]+) s")


def lu_unit(repeats: int = 5) -> float:
    """Seconds of one single-threaded ScaledLU of the 16 x 16 flexible panel (best of
    ``repeats``)."""
    import numpy as np
    from threadpoolctl import threadpool_limits

    from skfem_narrowgap.paper.flexible_panel import panel_system
    from skfem_narrowgap.solvers.linalg import ScaledLU

    A = panel_system(3e-3, 16).operator.matrix(2 * np.pi * 10.0).tocsc()
    times = []
    with threadpool_limits(1):
        for _ in range(repeats):
            t = time.perf_counter()
            ScaledLU(A)
            times.append(time.perf_counter() - t)
    return min(times)


def busy_cpu_seconds() -> float | None:
    """CPU seconds all processes of the machine have used since boot (``/proc/stat``: all
    but idle and I/O wait), or None where there is no such file."""
    try:
        with open("/proc/stat") as f:
            ticks = [int(v) for v in f.readline().split()[1:]]
    except (OSError, ValueError):
        return None
    idle = ticks[3] + (ticks[4] if len(ticks) > 4 else 0)
    return (sum(ticks[:8]) - idle) / os.sysconf("SC_CLK_TCK")


def run_once(workers: int) -> dict:
    """One ``narrowgap reproduce`` in a fresh process: wall and CPU seconds, stage ends, and
    the CPU seconds the machine's other processes used meanwhile (None if unknown)."""
    env = {k: v for k, v in os.environ.items() if k not in THREAD_VARIABLES}
    out = tempfile.mkdtemp(prefix="reproduce-speed-")
    command = shutil.which("narrowgap") or "narrowgap"
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    busy = busy_cpu_seconds()
    t = time.perf_counter()
    try:
        proc = subprocess.run([command, "reproduce", "--out", os.path.join(out, "r"),
                               "--workers", str(workers)], env=env, capture_output=True,
                              text=True, check=True)
    finally:
        wall = time.perf_counter() - t
        shutil.rmtree(out, ignore_errors=True)
    busy_after = busy_cpu_seconds()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    others = None if busy is None or busy_after is None else max(busy_after - busy - cpu, 0.0)
    stages = {int(m[1]): float(m[3]) for m in STAGE_END.finditer(proc.stderr)}
    return {"wall": wall, "cpu": cpu, "stages": stages, "others_cpu": others}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=3, help="reproductions, each a fresh process")
    ap.add_argument("--workers", type=int, default=2, help="narrowgap reproduce --workers")
    args = ap.parse_args(argv)
    unit_before = lu_unit()
    runs = []
    for i in range(args.runs):
        r = run_once(args.workers)
        runs.append(r)
        ends = ", ".join(f"{k}: {v:.1f}" for k, v in sorted(r["stages"].items()))
        others = ("" if r["others_cpu"] is None
                  else f", other processes' CPU meanwhile {r['others_cpu']:.1f} s")
        print(f"run {i + 1}/{args.runs}: wall {r['wall']:.1f} s, CPU {r['cpu']:.1f} s"
              f"{others}; stage ends (s) {ends}", flush=True)
    unit = min(unit_before, lu_unit())
    wall = [r["wall"] for r in runs]
    cpu = [r["cpu"] for r in runs]
    print(f"LU unit (ScaledLU, 16 x 16 flexible panel, 1 thread): {unit * 1e3:.1f} ms "
          f"(before the runs {unit_before * 1e3:.1f} ms); {os.cpu_count()} cores, load "
          f"average {os.getloadavg()[0]:.2f} now")
    for name, v in (("wall", wall), ("CPU", cpu)):
        print(f"narrowgap reproduce --workers {args.workers}, {name}: min {min(v):.1f} s, "
              f"median {statistics.median(v):.1f} s, max {max(v):.1f} s = "
              f"{min(v) / unit:.0f} / {statistics.median(v) / unit:.0f} LU units (min / "
              f"median)")
    verdict = "meets" if min(wall) < GOAL_S else "misses"
    print(f"goal: wall < {GOAL_S:.0f} s on two cores, idle machine: the best run {verdict} it "
          f"({min(wall):.1f} s)")


if __name__ == "__main__":
    main()
