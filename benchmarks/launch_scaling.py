"""How the stowed wing's GEVS random vibration scales with the mesh: a table and exponents.

The wing of :mod:`launch_speed` (three flexible panels 5 mm apart, rigid corner hold-downs,
loss factor 0.02) on n x n meshes per panel: for each n, in a fresh process, the unknowns, the
LU unit (one single-threaded symmetric-scaled SuperLU of the coupled operator at 10 Hz, timed
in that process), the wall time of ``random_vibration`` to ``--tol``, the time in LU units,
the frequencies sampled and the peak resident memory of the process. Then the exponents of
the least-squares fits ``time ~ unknowns^a`` and ``LU unit ~ unknowns^b``.

Usage: ``python benchmarks/launch_scaling.py [--n 8 12 16 24 32] [--tol 1e-2]``.
Each size runs in its own process (its peak memory is its own).
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from launch_speed import lu_unit, wing  # noqa: E402  (the same wing and yardstick)

from skfem_narrowgap.launch.spectra import GEVS_COMPONENT_QUALIFICATION  # noqa: E402
from skfem_narrowgap.launch.vibration import random_vibration  # noqa: E402


def one(n: int, tol: float) -> dict:
    """The row of one mesh, measured in this process."""
    system = wing(n)
    unit = lu_unit(system)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="reduced frequency")
        t = time.perf_counter()
        r = random_vibration(system, GEVS_COMPONENT_QUALIFICATION, points=[(0.0, 0.0)],
                             tol=tol)
        seconds = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20  # KiB -> GiB (Linux)
    return {"n": n, "unknowns": system.n, "lu_unit_s": unit, "seconds": seconds,
            "lu_units": seconds / unit, "frequencies": r.samples, "peak_gib": peak,
            "rms_w0_m": float(r.rms["w 0"][0])}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, nargs="+", default=[8, 12, 16, 24, 32])
    ap.add_argument("--tol", type=float, default=1e-2)
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)  # a child: one size, as JSON
    args = ap.parse_args(argv)
    if args.one is not None:
        print(json.dumps(one(args.one, args.tol)))
        return
    rows = []
    print(f"{'n':>4} {'unknowns':>9} {'LU unit':>9} {'time':>8} {'LU units':>9} "
          f"{'freqs':>6} {'peak':>8}  RMS w 0")
    for n in args.n:
        out = subprocess.run([sys.executable, __file__, "--one", str(n), "--tol",
                              str(args.tol)], check=True, capture_output=True, text=True)
        row = json.loads(out.stdout.strip().splitlines()[-1])
        rows.append(row)
        print(f"{n:>4} {row['unknowns']:>9} {row['lu_unit_s'] * 1e3:>7.1f}ms "
              f"{row['seconds']:>7.1f}s {row['lu_units']:>9.0f} {row['frequencies']:>6} "
              f"{row['peak_gib']:>6.2f}GiB  {row['rms_w0_m']:.6e} m", flush=True)
    if len(rows) >= 2:
        dofs = np.log([r["unknowns"] for r in rows])
        for key, label in (("seconds", "time"), ("lu_unit_s", "LU unit"),
                           ("peak_gib", "peak memory")):
            a = np.polyfit(dofs, np.log([r[key] for r in rows]), 1)[0]
            print(f"{label} ~ unknowns^{a:.2f}")


if __name__ == "__main__":
    main()
