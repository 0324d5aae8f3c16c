"""The finite element gap: the narrow gap equation on a 2-D mesh of the gap plane.

* :mod:`~skfem_narrowgap.fe.gap.gap_fe`: :class:`GapFE`, the gap (assemble once, combine per
  frequency, solve);
* :mod:`~skfem_narrowgap.fe.gap.edges`: open, closed and lengthened edges;
* :mod:`~skfem_narrowgap.fe.gap.width`: the gap width, uniform or ``h0(x, y)``;
* :mod:`~skfem_narrowgap.fe.gap.matrices`: its matrices;
* :mod:`~skfem_narrowgap.fe.gap.operator`: the split-form operator the solvers use;
* :mod:`~skfem_narrowgap.fe.gap.wall`: the wall motion and its loads;
* :mod:`~skfem_narrowgap.fe.gap.pressure`: :class:`GapPressure`, the pressure at one
  frequency;
* :mod:`~skfem_narrowgap.fe.gap.rigid_wall`: :class:`RigidGapFE`, a rigid panel's 3 x 3 gap
  load matrix.

SI units, time dependence ``exp(i omega t)``.
"""

from .edges import VEIJOLA, edge_elongation
from .gap_fe import GapFE
from .pressure import GapPressure
from .rigid_wall import RigidGapFE

__all__ = ["GapFE", "GapPressure", "RigidGapFE", "VEIJOLA", "edge_elongation"]
