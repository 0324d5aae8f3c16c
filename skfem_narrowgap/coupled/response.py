"""Harmonic response of a coupled panel: its loads and probes as the right-hand side and the
outputs of a frequency sweep on the panel's split operator.

SI units, time dependence ``exp(i omega t)``; w positive in +z. The sweep itself is
:func:`skfem_narrowgap.solvers.harmonic.sweep` (matrices only); this module turns the panel's
loads (:mod:`~skfem_narrowgap.coupled.loads`) and points into vectors and probe matrices, and
the sweep's solutions into a :class:`~skfem_narrowgap.coupled.harmonic_result.HarmonicResponse`.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from ..fe.meshes.location import probe_matrix
from ..physics.parameters import gap_validity_warnings
from ..solvers.harmonic import check_frequencies, check_tolerance, sweep
from ..solvers.operator import SplitVector
from ..solvers.progress import ProgressLike
from ..solvers.reduced_model import ReducedModel
from ..solvers.rom import DEFAULT_TOL, reduced_sweep
from ..solvers.threads import solver_threads
from .harmonic_result import HarmonicResponse
from .loads import BaseMotion, OuterPressure, PointForce, omega_squared

if TYPE_CHECKING:
    from .system import CoupledSystem

__all__ = ["LOADS", "load_list", "load_vector", "split_rhs", "probe_outputs",
           "harmonic_response", "sweep_validity_warnings"]

#: The loads a harmonic response takes.
LOADS = (PointForce, OuterPressure, BaseMotion)


def load_list(load, n_plates: int) -> list:
    """``load`` (one load or a sequence) as a checked list: loads of the kinds in
    :data:`LOADS`, each on an existing plate, a base motion alone."""
    loads = [load] if isinstance(load, LOADS) else list(load) \
        if isinstance(load, Sequence) else []
    if not loads or not all(isinstance(ld, LOADS) for ld in loads):
        raise TypeError("load must be a PointForce, OuterPressure, BaseMotion or a "
                        f"non-empty sequence of them, got {load!r}")
    if any(isinstance(ld, BaseMotion) for ld in loads) and len(loads) > 1:
        raise ValueError("a BaseMotion cannot be combined with other loads (its "
                         "displacements are absolute); run two sweeps and add them")
    for ld in loads:
        _plates_of(ld, n_plates)
    return loads


def _plates_of(ld, n_plates: int) -> range:
    """The plates a load acts on."""
    if isinstance(ld, BaseMotion):
        return range(n_plates)
    i = ld.plate
    if isinstance(i, bool) or not isinstance(i, numbers.Integral) or not 0 <= i < n_plates:
        raise ValueError(f"{type(ld).__name__}.plate must be an index in "
                         f"[0, {n_plates - 1}], got {i!r}")
    return range(int(i), int(i) + 1)


def load_vector(system: CoupledSystem, loads: list, omega: complex) -> np.ndarray:
    """The free-DOF right-hand side of ``loads`` (checked by :func:`load_list`) at omega."""
    return split_rhs(system, loads)(omega)


def _plate_loads(system: CoupledSystem, loads: list) -> np.ndarray:
    """The loads' plate rows at omega = 1 (a base motion's inertia: times omega^2)."""
    plates = [np.zeros(pl.ndofs, dtype=complex) for pl in system.plates]
    for ld in loads:
        for i in _plates_of(ld, len(system.plates)):
            plates[i] += ld.vector(system, i, 1.0)
    return system.join(plates)


def split_rhs(system: CoupledSystem, loads: list) -> SplitVector:
    """The loads as a split vector: fixed, or omega^2 times a fixed one (base motion), plus
    the blocks' right-hand sides of a base motion (a radiating face sees the absolute motion:
    ``omega e_n(omega)`` times fixed vectors, :mod:`~skfem_narrowgap.coupled.radiation_terms`)."""
    b = _plate_loads(system, loads)
    if not isinstance(loads[0], BaseMotion):
        return SplitVector.fixed(b)
    vectors, coefficients = [b], [omega_squared]
    for blk in system.blocks:
        for vec, coefficient in blk.base_vectors(system):
            vectors.append(loads[0].amplitude * vec)
            coefficients.append(coefficient)
    return SplitVector(tuple(vectors), tuple(coefficients))


def _is_point_set(points) -> bool:
    """True if ``points`` is one plate's points rather than a sequence of them, one per plate:
    a list of tuples (x, y) or an array (nested list) of shape (2, k)."""
    if isinstance(points, list | tuple) and points and all(isinstance(q, tuple)
                                                           for q in points):
        return True
    try:
        return np.ndim(points) == 2
    except ValueError:  # ragged: one entry per plate
        return False


def _plate_probes(system: CoupledSystem, plate_points) -> list:
    npl = len(system.plates)
    if plate_points is None:
        return [None] * npl
    if npl == 1 and not (isinstance(plate_points, list | tuple) and len(plate_points) == 1
                         and (plate_points[0] is None
                              or (not isinstance(plate_points[0], tuple)
                                  and _is_point_set(plate_points[0])))):
        plate_points = [plate_points]
    if not isinstance(plate_points, list | tuple | np.ndarray) or len(plate_points) != npl:
        raise ValueError(f"plate_points must give one set of points (an array (2, k) or a "
                         f"list of tuples (x, y)) or None per plate ({npl}), got "
                         f"{plate_points!r}")
    names = ["plate_points"] if npl == 1 else [f"plate_points[{i}]" for i in range(npl)]
    return [None if pts is None else system.plates[i].normal_displacement(pts, name=names[i])
            for i, pts in enumerate(plate_points)]


def probe_outputs(system: CoupledSystem, plate_points, pressure_points
                  ) -> tuple[dict[str, sp.csr_matrix], dict[str, np.ndarray]]:
    """Probe matrices on the unknowns, ``"w i"`` (plate i) and ``"p"`` (pressure), and the
    probes' values of each plate's rigid translation (for absolute displacements).

    Points are arrays of shape (2, k) (row 0 the x, row 1 the y, m) or lists of tuples
    ``(x, y)`` (:func:`~skfem_narrowgap.fe.meshes.location.as_points`); each must lie on its mesh.
    """
    out, rigid = {}, {}
    for i, pr in enumerate(_plate_probes(system, plate_points)):
        if pr is not None:
            out[f"w {i}"] = (pr @ system.dofs.restriction(f"plate {i}")).tocsr()
            rigid[f"w {i}"] = pr @ system.rigid_modes[i]
    n_gaps = len(system.gaps)
    per_gap = _per_gap_points(pressure_points, n_gaps)
    probes = []
    for j, pts in enumerate(per_gap):
        if pts is not None:
            name = "pressure_points" if n_gaps == 1 else f"pressure_points[{j}]"
            where = "the gap mesh" if n_gaps == 1 else f"the mesh of gap {j}"
            probe = probe_matrix(system.gaps[j].basis, pts, name, where)
            probes.append(probe @ system.dofs.restriction(system.pressure_field(j)))
    if probes:
        out["p"] = sp.vstack(probes).tocsr()
    return out, rigid


def _per_gap_points(pressure_points, n_gaps: int) -> list:
    """``pressure_points`` as one set of points (or None) per gap: a stack takes a sequence
    with one entry per gap; the columns of the result's ``p`` follow that order."""
    if pressure_points is None:
        return [None] * n_gaps
    if n_gaps == 1:
        return [pressure_points]
    if (not isinstance(pressure_points, list | tuple) or len(pressure_points) != n_gaps
            or _is_point_set(pressure_points)):
        raise ValueError(f"pressure_points must give one set of points (an array (2, k) or "
                         f"a list of tuples (x, y)) or None per gap ({n_gaps}), got "
                         f"{pressure_points!r}")
    return list(pressure_points)


def sweep_validity_warnings(system: CoupledSystem, frequency_hz, *,
                            stacklevel: int = 1) -> list[str]:
    """Warn (:class:`~skfem_narrowgap._checks.ModelValidityWarning`) once per gap of
    ``system`` whose reduced frequency ``k = omega h0 / c0`` exceeds 0.1 at the highest of
    ``frequency_hz`` (Hz); the narrowness and the Knudsen number were warned when the gap was
    built. ``stacklevel``: 1 the line calling this function, 2 its caller. Returns the
    messages."""
    messages = []
    for gap in system.gaps:
        h_max = gap.h0 if gap.uniform else gap.narrowness * gap.half_width
        messages += gap_validity_warnings(h_max, gap.half_width, gap.gas, frequency_hz,
                                          stacklevel=stacklevel + 1, g_max=np.inf,
                                          knudsen_max=np.inf)
    return messages


#: ``method="auto"`` uses the reduced model from this many frequencies on.
ROM_MIN_FREQUENCIES = 8
METHODS = ("auto", "rom", "direct")


def harmonic_response(system: CoupledSystem, frequency_hz, load, *, plate_points=None,
                      pressure_points=None, fields: bool = True,
                      progress: ProgressLike = None, method: str = "auto",
                      tol: float = DEFAULT_TOL, hold_down_forces: bool = False,
                      stacklevel: int = 1,
                      reduced_model: ReducedModel | None = None) -> HarmonicResponse:
    """:meth:`CoupledPanel.harmonic_response <skfem_narrowgap.coupled.panel.CoupledPanel.
    harmonic_response>` (its docstring has the parameters).

    ``stacklevel`` says where the validity warning (a reduced frequency ``k = omega h0 / c0``
    above 0.1 at the highest frequency, once per call) points: 1 the line calling this
    function, 2 its caller. ``reduced_model``
    (:class:`~skfem_narrowgap.solvers.reduced_model.ReducedModel`): the reduced model to start
    from and extend, kept between calls of one load and one set of outputs (``method="rom"``).
    """
    with solver_threads():
        f = check_frequencies("frequency_hz", frequency_hz)
        tol = check_tolerance("tol", tol)  # whichever method the sweep takes
        system.check_plates_unchanged()
        loads = load_list(load, len(system.plates))
        outputs, rigid_w = probe_outputs(system, plate_points, pressure_points)
        forces, rigid_supports = {}, False
        if hold_down_forces:
            if system.hold_downs is None:
                raise ValueError(f"hold_down_forces=True needs a PanelStack with hold_downs, got "
                                 f"a {type(system).__name__}")
            forces, rigid_supports = system.hold_down_outputs()
            for name, parts in forces.items():
                outputs.update({f"h{key} {name}": A for key, A in parts.items()})
        sweep_validity_warnings(system, f, stacklevel=stacklevel + 1)
        method, result = _solve(system, f, loads, outputs, method, fields, progress, tol,
                                reduced_model)
        base = loads[0].amplitude if isinstance(loads[0], BaseMotion) else 0.0
        U = P = others = None
        if fields:
            plates, P = system.split(result.states.T)
            U = [(u + base * r[:, None]).T for u, r in zip(plates, system.rigid_modes, strict=True)]
            P = P.T
            others = _block_fields(system, result.states)
        w = []
        for i in range(len(system.plates)):
            key = f"w {i}"
            wi = result.outputs.get(key, np.zeros((f.size, 0), dtype=complex))
            if key in rigid_w:  # absolute displacement: relative plus base
                wi = wi + base * rigid_w[key]
            w.append(wi)
        p = result.outputs.get("p", np.zeros((f.size, 0), dtype=complex))
        held = _hold_down_forces(system, loads, forces, rigid_supports, result.outputs, f) \
            if hold_down_forces else None
        amp = loads[0].amplitude if len(loads) == 1 else 1.0
        return HarmonicResponse(f, U, P, w, p, loads[0].unit, result.seconds, complex(amp),
                                panel_fingerprint=system.fingerprint,
                                error_estimate=result.error_estimate, method=method,
                                factorizations=result.factorizations, roundoff=result.roundoff,
                                hold_down_forces=held, block_fields=others)


def _block_fields(system: CoupledSystem, states: np.ndarray) -> dict[str, np.ndarray]:
    """The fields of the blocks' own unknowns (not the plates', not the gaps' pressures) of
    the solutions ``states`` (n_f, n): ``{name: (n_f, size)}``."""
    structural = {f"plate {i}" for i in range(len(system.plates))}
    gaps = {system.pressure_field(j) for j in range(len(system.gaps))}
    parts = system.dofs.split(states.T)
    return {name: u.T for name, u in parts.items() if name not in structural | gaps}


def _solve(system: CoupledSystem, f: np.ndarray, loads: list, outputs: dict, method: str,
           fields: bool, progress: ProgressLike, tol: float,
           reduced_model: ReducedModel | None):
    """``(method, Sweep)``: the sweep over ``f`` (Hz) by the reduced model or directly."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if method == "auto":
        method = ("rom" if system.operator.is_split and f.size >= ROM_MIN_FREQUENCIES
                  else "direct")
    if method == "rom":
        return method, reduced_sweep(system.operator, 2 * np.pi * f, split_rhs(system, loads),
                                     outputs=outputs, tol=tol, keep_states=fields,
                                     progress=progress, label="harmonic response (reduced)",
                                     reduced_model=reduced_model)
    return method, sweep(system.operator, 2 * np.pi * f, split_rhs(system, loads),
                         outputs=outputs, keep_states=fields, progress=progress,
                         label="harmonic response")


def _hold_down_forces(system, loads: list, forces: dict, rigid: bool, y: dict,
                      f: np.ndarray) -> dict[str, np.ndarray]:
    """The hold-down forces (N, (n_f, n_points)) from the sweep's outputs ``y``:
    ``(1 + i eta) y_K - y_C - omega^2 y_M``, less the load on the supported DOFs for rigid
    hold-downs (:meth:`PanelStack.hold_down_outputs`)."""
    om2 = (2 * np.pi * f)[:, None] ** 2
    stiff = complex(1.0, system.loss_factor)
    out = {}
    for i, name in enumerate(forces):
        F = stiff * y[f"hK {name}"] - y[f"hC {name}"] - om2 * y[f"hM {name}"]
        if rigid:  # plate i: the load vector's supported rows (a base motion: omega^2 b)
            b = sum((ld.vector(system, i, 1.0) for ld in loads if i in _plates_of(ld, len(
                system.plates))), np.zeros(system.plates[i].ndofs, dtype=complex))
            b = b[system.hold_down_dofs[i]][None, :]
            F = F - (om2 * b if isinstance(loads[0], BaseMotion) else b)
        out[name] = F
    return out
