r"""A stowed stack of panels: N plates, the gaps between them and the spacecraft wall, joined
at hold-down points.

SI units, time dependence ``exp(i omega t)``; w positive in +z, away from the wall. The plates
are numbered from the wall outwards (plate 0 the innermost). With a wall, gap j lies between
plate j - 1 (the wall for j = 0) and plate j; without one, gap j lies between plate j and
plate j + 1. Each gap is its own :class:`~skfem_narrowgap.fe.gap.gap_fe.GapFE` (width, mesh, gas,
open edges); its opening is :math:`W_j = w_{above} - w_{below}` (the wall does not move
relative to the base), and its pressure pushes the plate above in +z and the plate below in
-z: the equations of :mod:`skfem_narrowgap.coupled.panel` with one pressure field per gap,

.. math::

    (K_i - \omega^2 M_i) U_i - \sum_j \sigma_{ij} C_{ij}^T P_j = F_i, \qquad
    -\omega^2 \rho_0 \sum_i \sigma_{ij} C_{ij} U_i + A_j(\omega) P_j = 0,

:math:`\sigma_{ij} = +1` when plate i lies above gap j, -1 below, 0 when it does not bound
it. The operator is the same :class:`~skfem_narrowgap.solvers.operator.SplitOperator`, with
the terms ``S j``, ``Ma j`` of each uniform gap; harmonic responses, the reduced sweep and the
complex modes work on it unchanged.

Hold-downs (:class:`HoldDowns`) are points through all panels: rigid (w = 0 at each plate's
vertex nearest the point, relative to the base) or springs in series, one per interface
(base to plate 0, plate 0 to plate 1, ...), the way a hold-down bolt's snubbers join a stack.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .._checks import as_number_array
from ..fe.gap.gap_fe import GapFE
from ..fe.meshes.location import as_points
from ..structures.contract import Structure, check_structure
from .layout import fixed_dofs
from .panel import CoupledPanel
from .system import outer_air_list

__all__ = ["HoldDowns", "PanelStack"]


@dataclass(frozen=True)
class HoldDowns:
    """Hold-down points through a stack of panels.

    Parameters
    ----------
    points : sequence of (x, y) or array_like of shape (2, k)
        The hold-down points (m), in the forms of
        :func:`~skfem_narrowgap.fe.meshes.location.as_points` (a list of tuples ``(x, y)``, or an
        array whose rows are x and y); each must lie on every plate. Rigid hold-downs must
        differ and be held at different mesh vertices (each reports the whole reaction at
        its vertex: two at one vertex would count it twice).
    stiffness : None, float or sequence of float
        None: rigid (w = 0 at every plate, relative to the base). A number (N/m): a spring
        of that stiffness at every interface of every point; a sequence: one stiffness per
        interface, from the base to plate 0, plate 0 to plate 1, and so on (N plates: N
        values).
    """

    points: Sequence[tuple[float, float]]
    stiffness: float | Sequence[float] | None = None

    def __post_init__(self) -> None:
        pts = as_points("HoldDowns.points", self.points)  # (2, k), as everywhere else
        if pts.shape[1] == 0:
            raise ValueError(f"HoldDowns.points must hold at least one point (x, y) in m, got "
                             f"{self.points!r}")
        _, first, count = np.unique(pts.T, axis=0, return_index=True, return_counts=True)
        if self.stiffness is None and np.any(count > 1):  # springs in parallel are fine
            i = int(first[np.flatnonzero(count > 1)[0]])
            j = int(next(k for k in range(i + 1, pts.shape[1])
                         if np.array_equal(pts[:, k], pts[:, i])))
            raise ValueError(f"HoldDowns.points[{i}] and HoldDowns.points[{j}] are the same "
                             f"point ({pts[0, i]:.6g}, {pts[1, i]:.6g}) m: give each hold-down "
                             f"once (a rigid one reports the whole reaction at its point)")
        if self.stiffness is not None:
            k = as_number_array("HoldDowns.stiffness", self.stiffness)
            if np.iscomplexobj(k) or k.ndim > 1 or k.size == 0 or not np.all(np.isfinite(k)) \
                    or np.any(k <= 0):
                raise ValueError(f"HoldDowns.stiffness must be None, a number or a sequence of "
                                 f"numbers > 0 (N/m; valid range (0, inf)), got "
                                 f"{self.stiffness!r}")

    @property
    def xy(self) -> list[tuple[float, float]]:
        """The points as tuples ``(x, y)`` (m)."""
        pts = as_points("HoldDowns.points", self.points)
        return [(float(x), float(y)) for x, y in pts.T]

    @property
    def rigid(self) -> bool:
        """True for rigid hold-downs."""
        return self.stiffness is None

    def interface_stiffness(self, n_plates: int) -> np.ndarray:
        """The stiffness of each interface (base to plate 0, ...), N/m: ``n_plates`` values."""
        k = np.atleast_1d(np.asarray(self.stiffness, dtype=float))
        if k.size == 1:
            return np.full(n_plates, float(k[0]))
        if k.size != n_plates:
            raise ValueError(f"HoldDowns.stiffness must give one stiffness per interface "
                             f"({n_plates}: base to plate 0, ..., plate {n_plates - 2} to "
                             f"plate {n_plates - 1}), got {k.size}")
        return k


def _check_distinct_hold_downs(xy: list[tuple[float, float]],
                               dofs: list[np.ndarray]) -> None:
    """Two rigid hold-downs held at one DOF of a plate (the vertex nearest both) would each
    report the whole reaction there, and the stack's hold-down force would count it twice
    (springs at one vertex act in parallel, each with its own force)."""
    for i, d in enumerate(dofs):
        _, first, count = np.unique(d, return_index=True, return_counts=True)
        if np.any(count > 1):
            a = int(first[np.flatnonzero(count > 1)[0]])
            b = int(next(k for k in range(a + 1, d.size) if d[k] == d[a]))
            raise ValueError(
                f"HoldDowns.points[{a}] = ({xy[a][0]:.6g}, {xy[a][1]:.6g}) m and "
                f"HoldDowns.points[{b}] = ({xy[b][0]:.6g}, {xy[b][1]:.6g}) m are held at the "
                f"same vertex of plates[{i}] (the one nearest both): each would report the "
                f"whole reaction there, counting it twice; merge them into one hold-down, or "
                f"refine the mesh so that each has a vertex of its own")


def _plate_list(plates) -> list[Structure]:
    if isinstance(plates, str) or not isinstance(plates, Sequence) or not plates:
        raise TypeError(f"plates must be a non-empty sequence of structures (Plate, ...), got "
                        f"{plates!r}")
    for i, pl in enumerate(plates):
        check_structure(pl, f"plates[{i}]")
    for i, pl in enumerate(plates):
        same = [j for j, q in enumerate(plates) if q is pl and j != i]
        if same:
            raise ValueError(f"plates[{i}] and plates[{same[0]}] are the same object: "
                             "give one structure per panel")
    return list(plates)


class PanelStack(CoupledPanel):
    r"""N plates, one above the other, with a gap between neighbours and (``wall=True``) one
    between plate 0 and the spacecraft wall (module docstring; ``exp(i omega t)``, SI units).

    Parameters
    ----------
    plates : sequence of Plate
        From the wall outwards; a plate may be smaller than its neighbour (each gap's mesh
        must lie within the plates that bound it).
    supports : sequence or dict or None
        One entry per plate (edge conditions ``{boundary: condition}``, DOF indices, or None),
        or one dict for all plates.
    gaps : sequence of GapFE or None
        ``len(plates)`` gaps with a wall (gap 0 between the wall and plate 0), one fewer
        without; each with its own width, mesh, gas and edges. None: the stack in vacuum
        (plates and hold-downs only, the same unknowns for the plates).
    hold_downs : HoldDowns, optional
        Points through all panels, rigid or springs (their forces:
        :meth:`hold_down_force_rows`).
    wall : bool
        Whether plate 0 faces the spacecraft wall across gap 0.
    loss_factor : float
        Structural damping of the panels and hold-downs, eta in [0, 1): stiffness
        ``(1 + i eta) K`` (a modal damping ratio of about eta / 2); 0 (default) undamped,
        which leaves a stack in vacuum with infinite resonant peaks.
    outer_air : OuterRadiation or sequence of them, optional
        The baffled radiation of outer faces (usually the outermost plate's,
        ``OuterRadiation(plate=len(plates) - 1)``) as operator terms
        (:mod:`~skfem_narrowgap.coupled.radiation_terms`).

    Notes
    -----
    Every plate's outer face (for :class:`~skfem_narrowgap.coupled.loads.OuterPressure`) is
    its +z face: a positive pressure pushes it towards the wall. A base motion moves the
    wall, the supports and the hold-downs together. The results of a stack hold the
    pressures of all gaps one after the other (gap 0 first): ``pressure_shapes`` and
    ``HarmonicResponse.pressure`` by rows, :meth:`split_pressure` separates them;
    ``pressure_points`` take one set of points (or None) per gap and ``p`` has their
    columns in that order.
    """

    def __init__(self, plates: Sequence[Structure], supports, gaps: Sequence[GapFE], *,
                 hold_downs: HoldDowns | None = None, wall: bool = True,
                 loss_factor: float = 0.0, outer_air=None, blocks: Sequence = ()) -> None:
        plates = _plate_list(plates)
        n = len(plates)
        if not isinstance(wall, bool):
            raise TypeError(f"wall must be True or False, got {wall!r}")
        vacuum = gaps is None
        gaps = [] if vacuum else list(gaps) if isinstance(gaps, Sequence) else [gaps]
        for j, g in enumerate(gaps):
            if not isinstance(g, GapFE):
                raise TypeError(f"gaps[{j}] must be a GapFE, got {type(g).__name__}")
        want = 0 if vacuum else n if wall else n - 1
        if len(gaps) != want or (want == 0 and not vacuum):
            raise ValueError(f"a stack of {n} plates {'on' if wall else 'without'} a wall needs "
                             f"{want} gaps (one between each pair of neighbours"
                             f"{' and one between the wall and plate 0' if wall else ''}), "
                             f"got {len(gaps)}")
        if isinstance(loss_factor, bool) or not isinstance(loss_factor, numbers.Real) or \
                not 0 <= loss_factor < 1:
            raise ValueError(f"loss_factor must be a number in [0, 1) (structural damping "
                             f"eta, K -> (1 + i eta) K), got {loss_factor!r}")
        if hold_downs is not None and not isinstance(hold_downs, HoldDowns):
            raise TypeError(f"hold_downs must be HoldDowns or None, got {hold_downs!r}")
        if isinstance(supports, dict) or supports is None:
            supports = [supports] * n
        if not isinstance(supports, Sequence) or len(supports) != n:
            raise ValueError(f"supports must give one entry per plate ({n}) or one dict for "
                             f"all, got {supports!r}")
        fixed = [fixed_dofs(pl, b, f"supports[{i}]") for i, (pl, b) in
                 enumerate(zip(plates, supports, strict=True))]
        self.hold_downs = hold_downs
        self.hold_down_dofs: list[np.ndarray] = []  # per plate, the w-DOF at each point
        links = ()
        if hold_downs is not None:
            self.hold_down_dofs = [
                np.array([pl.dofs_for({}, point_supports=[tuple(map(float, xy))])[0]
                          for xy in hold_downs.xy]) for pl in plates]
            if hold_downs.rigid:
                _check_distinct_hold_downs(hold_downs.xy, self.hold_down_dofs)
                fixed = [np.union1d(f, d) for f, d in zip(fixed, self.hold_down_dofs,
                                                          strict=True)]
            else:
                links = self._springs(hold_downs.interface_stiffness(n))
        below = 0 if wall else 1  # plate index above gap j is j + below
        self.vacuum = vacuum
        gap_plates = [((j + below, 1),) if (wall and j == 0) else
                      ((j + below, 1), (j + below - 1, -1)) for j in range(len(gaps))]
        self.wall = wall
        self._setup(plates, fixed, gaps, gap_plates, [1] * n, links, loss_factor,
                    outer_air_list(outer_air), blocks)

    def _springs(self, k: np.ndarray) -> tuple:
        """The hold-down springs as links ``(i, dof_i, i - 1 or None, dof, stiffness)``."""
        links = []
        for p in range(len(self.hold_downs.xy)):
            for i, ki in enumerate(k):
                lower = (None, None) if i == 0 else (i - 1, int(self.hold_down_dofs[i - 1][p]))
                links.append((i, int(self.hold_down_dofs[i][p]), *lower, float(ki)))
        return tuple(links)

    def interfaces(self) -> list[str]:
        """Names of the interfaces, base side first: ``"base-0"``, ``"0-1"``, ..."""
        return ["base-0" if i == 0 else f"{i - 1}-{i}" for i in range(len(self.plates))]

    def hold_down_force_rows(self) -> dict[str, np.ndarray]:
        """For spring hold-downs, the force each spring carries as a linear function of the
        plates' w at the hold-down points: ``{interface: (n_points, 2) array}`` of the
        coefficients ``k`` and ``-k`` applied to (w of the upper plate, w of the lower one)
        relative to the base (N per m; tension positive when the upper plate moves away
        from the lower one, ``exp(i omega t)`` amplitudes). Rigid hold-downs carry the
        reactions of their supports, which are not a function of w at the points: ValueError.
        """
        if self.hold_downs is None or self.hold_downs.rigid:
            raise ValueError("hold_down_force_rows needs spring hold-downs (HoldDowns("
                             "points, stiffness=...)); rigid ones have no spring to read")
        k = self.hold_downs.interface_stiffness(len(self.plates))
        npts = len(self.hold_downs.xy)
        return {name: np.column_stack([np.full(npts, ki), np.full(npts, -ki)])
                for name, ki in zip(self.interfaces(), k, strict=True)}

    def gap_between(self, upper: int) -> int:
        """The index of the gap below plate ``upper``."""
        if isinstance(upper, bool) or not isinstance(upper, numbers.Integral) or \
                not (0 if self.wall else 1) <= upper < len(self.plates):
            raise ValueError(f"upper must be a plate index in [{0 if self.wall else 1}, "
                             f"{len(self.plates) - 1}] (a plate with a gap below it), got "
                             f"{upper!r}")
        return int(upper) if self.wall else int(upper) - 1

    def hold_down_outputs(self) -> tuple[dict[str, dict[str, sp.csr_matrix]], bool]:
        """The hold-down forces as fixed linear functions of the unknowns x, for a sweep's
        outputs: ``{name: {"K": A, "C": B, "M": D}}``, the force (N, per hold-down point)
        being ``(1 + i eta) A x - B x - omega^2 D x``, minus the load on the supported DOFs
        for rigid hold-downs (second value True); see :func:`~skfem_narrowgap.coupled.
        response.harmonic_response`.

        Rigid: ``"plate i"``, the reaction of the hold-downs on plate i at each point (+z):
        the supported rows of ``(K - omega^2 M) u - sum_j sigma_ij C_ij^T P_j - b``. Springs:
        per interface (:meth:`interfaces`), the spring force ``k (w_above - w_below)``
        (relative to the base; tension positive).

        The reactions leave out the outer air of a plate with
        :class:`~skfem_narrowgap.coupled.radiation_terms.OuterRadiation`: its load is
        projected on the plate's free DOFs, so the supported rows of it (the face pressure
        over the few cells at a point hold-down) are not in them.
        """
        if self.hold_downs is None:
            raise ValueError("this stack has no hold-downs (PanelStack(..., hold_downs="
                             "HoldDowns(points, stiffness)))")
        if "_hold_down_outputs" not in self.__dict__:  # fixed matrices: built once
            self.__dict__["_hold_down_outputs"] = self._build_hold_down_outputs()
        return self.__dict__["_hold_down_outputs"]

    def _build_hold_down_outputs(self) -> tuple[dict[str, dict[str, sp.csr_matrix]], bool]:
        n = self.n
        out = {}
        if not self.hold_downs.rigid:
            k = self.hold_downs.interface_stiffness(len(self.plates))
            for i, (name, ki) in enumerate(zip(self.interfaces(), k, strict=True)):
                rows, cols, vals = [], [], []
                for p in range(len(self.hold_downs.xy)):
                    rows.append(p)
                    cols.append(self.free_index(i, int(self.hold_down_dofs[i][p])))
                    vals.append(ki)
                    if i:
                        rows.append(p)
                        cols.append(self.free_index(i - 1,
                                                     int(self.hold_down_dofs[i - 1][p])))
                        vals.append(-ki)
                A = sp.csr_matrix((vals, (rows, cols)), shape=(len(self.hold_downs.xy), n))
                zero = sp.csr_matrix(A.shape)
                out[name] = {"K": A, "C": zero, "M": zero}
            return out, False
        for i, pl in enumerate(self.plates):
            d = self.hold_down_dofs[i]
            R = self.dofs.restriction(f"plate {i}")  # full plate DOFs <- unknowns
            A = (self.stiffness_matrices[i][d] @ R).tocsr()
            D = (self.mass_matrices[i][d] @ R).tocsr()
            B = sp.csr_matrix((len(d), n))
            for j, touching in enumerate(self.gap_plates):
                sigma = dict(touching).get(i)
                if sigma is not None:
                    g = self.gaps[j]
                    Cd = pl.face.coupling(g)[:, d].T  # (d, N_j)
                    B = B + sigma * (Cd @ self.dofs.restriction(self.pressure_field(j)))
            out[f"plate {i}"] = {"K": A, "C": B.tocsr(), "M": D}
        return out, True
