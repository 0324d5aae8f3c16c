"""Launch analyses of the stowed wing: GEVS random vibration in LU units, against the goal.

The wing of ``docs/examples/stowed_wing.py``: three flexible panels of section 4.4 (BFS
elements) stacked 5 mm apart against the wall, held at their four corners by rigid
hold-downs, loss factor 0.02, the paper's air in the three gaps. ``random_vibration`` under the
GEVS component qualification spectrum, the displacement at the centre of each panel, every
RMS to ``--tol``. The yardstick (one LU unit) is a single-threaded symmetric-scaled SuperLU of
the same coupled operator at 10 Hz, timed in the same process (the machines are shared and
noisy).

Then ``acoustic_response`` under the 140 dB example fairing spectrum, a diffuse field on the
outermost panel (plate 2), 20-2000 Hz, as in the example.

Usage: ``python benchmarks/launch_speed.py [--n 12] [--tol 1e-2] [--compare]``. Prints the
unknowns, the LU unit, and for each analysis the wall time, the time in LU units against its
goal (<= 100 LU units for the random vibration, <= 150 for the acoustic response, both with
every RMS to 1 %: the default ``--tol``), the frequencies sampled and the RMS values.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
from threadpoolctl import threadpool_limits

from skfem_narrowgap import GapFE, HoldDowns, PanelStack, Plate, rectangle_mesh
from skfem_narrowgap.launch.acoustic_noise import acoustic_response
from skfem_narrowgap.launch.bands import EXAMPLE_FAIRING_140DB
from skfem_narrowgap.launch.spectra import GEVS_COMPONENT_QUALIFICATION
from skfem_narrowgap.launch.vibration import random_vibration
from skfem_narrowgap.paper.flexible_panel import panel_material
from skfem_narrowgap.solvers.linalg import ScaledLU

LX, LY = 0.8375, 0.625  # half-lengths of a panel, m
H0 = 5e-3  # every gap, m
GOAL_LU = 100.0  # GEVS random vibration
GOAL_ACOUSTIC_LU = 150.0  # the 140 dB diffuse field on the outermost panel


def wing(n: int) -> PanelStack:
    """The three-panel wing on n x n meshes."""
    mesh = rectangle_mesh(LX, LY, n, n)
    panels = [Plate(mesh, panel_material()) for _ in range(3)]
    corners = [(-LX, -LY), (LX, -LY), (LX, LY), (-LX, LY)]
    return PanelStack(panels, None, [GapFE(mesh, h0=H0) for _ in range(3)],
                      hold_downs=HoldDowns(corners), loss_factor=0.02)


def lu_unit(system: PanelStack, repeats: int = 5) -> float:
    A = system.operator.matrix(2 * np.pi * 10.0).tocsc()
    with threadpool_limits(1):
        times = []
        for _ in range(repeats):
            t = time.perf_counter()
            ScaledLU(A)
            times.append(time.perf_counter() - t)
    return min(times)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=12, help="elements per side of each panel")
    ap.add_argument("--tol", type=float, default=1e-2,
                    help="relative accuracy of every RMS (the goals are stated for 1e-2)")
    ap.add_argument("--compare", action="store_true",
                    help="also run each analysis by its other method (the random vibration "
                         "with one LU per frequency, the acoustic response by one LU per frequency "
                         "too, instead of reduced models) "
                         "and print the largest relative difference of the RMS values")
    args = ap.parse_args(argv)
    system = wing(args.n)
    unit = lu_unit(system)
    print(f"stowed wing, 3 panels {args.n} x {args.n} (BFS): {system.n} unknowns; "
          f"LU unit {unit * 1e3:.1f} ms")
    analyses = {
        f"GEVS random vibration to {args.tol:g}": (GOAL_LU, "direct", lambda **kw: random_vibration(
            system, GEVS_COMPONENT_QUALIFICATION, points=[(0.0, 0.0)], tol=args.tol, **kw)),
        f"140 dB diffuse field on panel 2, 20-2000 Hz, to {args.tol:g}": (
            GOAL_ACOUSTIC_LU, "direct", lambda **kw: acoustic_response(
                system, EXAMPLE_FAIRING_140DB, points=[(0.0, 0.0)], plate=2, tol=args.tol,
                band=(20.0, 2000.0), **kw)),
    }
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="reduced frequency")
        for title, (goal, other, run) in analyses.items():
            t = time.perf_counter()
            r = run()
            seconds = time.perf_counter() - t
            _report(title, r, seconds, unit, goal)
            if args.compare:
                t = time.perf_counter()
                ref = run(method=other)
                seconds = time.perf_counter() - t
                diff = max(float(np.max(np.abs(np.asarray(r.rms[k]) / np.asarray(v) - 1)))
                           for k, v in ref.rms.items())
                print(f"  method={other!r}: {seconds:.1f} s = {seconds / unit:.0f} LU units, "
                      f"{ref.samples} frequencies; largest relative RMS difference {diff:.1e}")


def _report(title: str, r, seconds: float, unit: float, goal: float) -> None:
    print(f"{title}: {seconds:.1f} s = {seconds / unit:.0f} LU units (goal <= {goal:.0f}); "
          f"{r.samples} frequencies")
    for name, rms in r.rms.items():
        values = ", ".join(f"{v:.6e}" for v in np.atleast_1d(rms))
        print(f"  RMS {name}: {values} {r.units[name]}")


if __name__ == "__main__":
    main()
