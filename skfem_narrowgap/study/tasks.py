"""What a study computes at each point, and the function a worker runs for one point.

A task is a small picklable object: ``task.request()`` describes it (for the point keys) and
``task(model)`` computes on the model that the study's build function returned for the point,
returning a :class:`PointResult`: columns of the tidy table (one entry per row: per mode, per
frequency, or one row) and raw arrays. Three tasks are built in:

* :class:`Modes`: complex modes of a :class:`~skfem_narrowgap.coupled.panel.CoupledPanel`
  (:func:`~skfem_narrowgap.coupled.modes.coupled_modes`), one row per mode;
* :class:`Harmonic`: a harmonic response
  (:meth:`~skfem_narrowgap.coupled.panel.CoupledPanel.harmonic_response`), one row per
  frequency;
* :class:`RigidResponse`: the characteristics of a
  :class:`~skfem_narrowgap.reference.rigid.RigidPanel` (``response()``), one row.

Any other object with the same two methods is a task too (e.g. for a model of your own that
offers the operator contract, :class:`~skfem_narrowgap.solvers.operator.SplitOperator`).
SI units, time dependence ``exp(i omega t)``.
"""

from __future__ import annotations

import math
import numbers
import os
import socket
import time
import traceback
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from .._checks import check_size
from ..coupled.modes import coupled_modes

__all__ = ["PointResult", "Modes", "Harmonic", "RigidResponse", "run_point"]


@dataclass
class PointResult:
    """What a task computed at one point.

    Attributes
    ----------
    columns : dict of str to list
        Table columns, names with units (``frequency_hz``, ``damping_ratio``,
        ``added_mass_kg``), each a list with one entry per row of the point (numbers, strings
        or None); complex values split into ``_re`` / ``_im`` columns.
    arrays : dict of str to ndarray
        Raw arrays (complex allowed), saved beside the point's record (``.npz``).
    """

    columns: dict[str, list]
    arrays: dict[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        # checked where the task runs, so that a column that cannot be stored fails its point
        # (reported with the parameters) instead of the run when the point is written
        columns = {}
        for name, values in self.columns.items():
            if not isinstance(name, str) or not name:
                raise ValueError(f"PointResult column names must be non-empty strings, got "
                                 f"{name!r}")
            values = values.tolist() if isinstance(values, np.ndarray) else list(values)
            for v in values:
                if isinstance(v, numbers.Complex) and not isinstance(v, numbers.Real):
                    raise TypeError(f"PointResult column {name!r} holds the complex value "
                                    f"{v!r}: split it into {name}_re and {name}_im columns")
                if not (v is None or isinstance(v, str | bool | numbers.Real)):
                    raise TypeError(f"PointResult column {name!r} holds {type(v).__name__} "
                                    f"{v!r}: a table cell is a number, a string, a bool or "
                                    f"None")
            columns[name] = values
        object.__setattr__(self, "columns", columns)
        lengths = {k: len(v) for k, v in self.columns.items()}
        if len(set(lengths.values())) > 1:
            raise ValueError(f"PointResult.columns must have one length, got {lengths}")

    @property
    def n_rows(self) -> int:
        """Rows of the point in the table."""
        return len(next(iter(self.columns.values()))) if self.columns else 0


def _rows_of(d: Mapping, n: int) -> dict[str, list]:
    """The per-row entries of a ``to_dict()``: lists of length ``n``; None means nan rows."""
    out = {}
    for k, v in d.items():
        if isinstance(v, list) and len(v) == n:
            out[k] = v
        elif v is None:
            out[k] = [None] * n
    return out


def _check_int(name: str, value, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


def _check_float(name: str, value, low: float, high: float, unit: str,
                 open_low: bool = True) -> float:
    ok = (not isinstance(value, bool | str) and isinstance(value, int | float | np.number)
          and math.isfinite(value) and (value > low if open_low else value >= low)
          and value <= high)
    if not ok:
        lo = "(" if open_low else "["
        raise ValueError(f"{name} must be a number in {lo}{low:g}, {high:g}] {unit}, got "
                         f"{value!r}".replace("  ", " "))
    return float(value)


@dataclass(frozen=True)
class Modes:
    """Complex modes at each point: ``coupled_modes(model, n_modes, target_hz=..., tol=...)``.

    Parameters
    ----------
    n_modes : int
        Modes per point (>= 1): the lowest ``|omega|``, or the nearest to ``target_hz``.
    target_hz : float, optional
        Frequency ``|omega| / 2 pi`` (Hz, > 0) near which the modes are taken.
    tol : float
        Relative change of omega at which the iteration stops, in (0, 1e-3].
    shapes : bool
        Save the mode shapes with the raw arrays (``plate_shapes_0``, ...,
        ``pressure_shapes``; complex, one column per mode).

    Notes
    -----
    One row per mode, the columns of :meth:`CoupledModes.to_csv
    <skfem_narrowgap.coupled.modes_result.CoupledModes.to_csv>`: ``mode`` (0 the lowest),
    ``frequency_hz`` (``|omega| / 2 pi``), ``damped_frequency_hz``, ``damping_ratio``
    (``Im omega / |omega|``, not %), ``added_mass_kg``, ``vacuum_frequency_hz``, ...,
    ``omega_re_rad_s``, ``omega_im_rad_s`` (``exp(i omega t)``: Im > 0 decays).
    """

    n_modes: int = 1
    target_hz: float | None = None
    tol: float = 1e-10
    shapes: bool = False

    kind = "modes"

    def __post_init__(self) -> None:
        _check_int("Modes.n_modes", self.n_modes, 1)
        check_size("Modes.n_modes", int(self.n_modes), "modes")
        if self.target_hz is not None:
            _check_float("Modes.target_hz", self.target_hz, 0.0, math.inf, "Hz")
        _check_float("Modes.tol", self.tol, 0.0, 1e-3, "(relative)")

    def request(self) -> dict:
        """The task's description for the point keys."""
        return {"kind": self.kind, "n_modes": int(self.n_modes),
                "target_hz": None if self.target_hz is None else float(self.target_hz),
                "tol": float(self.tol), "shapes": bool(self.shapes)}

    def __call__(self, model) -> PointResult:
        """The modes of ``model`` (a CoupledPanel) as table columns and raw arrays."""
        modes = coupled_modes(model, int(self.n_modes), target_hz=self.target_hz, tol=self.tol)
        n = len(modes)
        columns = _rows_of(modes.to_dict(), n)
        arrays = {"omega": np.asarray(modes.omega, dtype=complex),
                  "frequency_hz": np.asarray(modes.frequency_hz, dtype=float),
                  "damping_ratio": np.asarray(modes.damping_ratio, dtype=float),
                  "added_mass_kg": np.asarray(modes.added_mass, dtype=float),
                  "vacuum_frequency_hz": np.asarray(modes.vacuum_frequency_hz, dtype=float),
                  "residual": np.asarray(modes.residual, dtype=float)}
        if self.shapes:
            for i, u in enumerate(modes.plate_shapes):
                arrays[f"plate_shapes_{i}"] = np.asarray(u)
            arrays["pressure_shapes"] = np.asarray(modes.pressure_shapes)
        return PointResult(columns, arrays)


def _as_points(name: str, points) -> tuple[tuple[float, float], ...] | None:
    if points is None:
        return None
    try:
        out = tuple((float(x), float(y)) for x, y in points)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a sequence of points (x, y) in m, e.g. "
                         f"[(0.3, 0.2)], got {points!r}") from None
    if not out or not all(math.isfinite(c) for p in out for c in p):
        raise ValueError(f"{name} must be one or more finite points (x, y) in m, got "
                         f"{points!r}")
    return out


@dataclass(frozen=True)
class Harmonic:
    """A harmonic response at each point:
    ``model.harmonic_response(frequency_hz, load, plate_points=..., fields=False)``.

    Parameters
    ----------
    frequency_hz : sequence of float
        Frequencies f > 0, Hz (omega = 2 pi f, ``exp(i omega t)``); one point's frequencies
        are solved together (one reduced model or one set of factorizations).
    load : PointForce, OuterPressure or BaseMotion
        The excitation (:mod:`skfem_narrowgap.coupled.loads`; N, Pa or m).
    plate_points : sequence of (x, y), optional
        Points on plate 0 (m) where w is returned.
    pressure_points : sequence of (x, y), optional
        Points in the gap (m) where the pressure is returned.
    method : {"auto", "rom", "direct"}
        How the sweep is solved (:meth:`CoupledPanel.harmonic_response
        <skfem_narrowgap.coupled.panel.CoupledPanel.harmonic_response>`).
    tol : float
        Relative tolerance of the reduced model, in (0, 1e-2].

    Notes
    -----
    One row per frequency: ``frequency_hz``; for plate ``i`` and its point ``k``
    ``w<i>_p<k>_re_m``, ``w<i>_p<k>_im_m`` (w in m, absolute, ``exp(i omega t)``) and
    ``w<i>_p<k>_abs_m``, ``transfer_w<i>_p<k>_abs_m_per_<unit>`` (``|w| / |amplitude|``, m/N,
    m/Pa or m/m); ``pressure_p<k>_re_pa``, ``pressure_p<k>_im_pa`` (Pa); ``error_estimate``
    (the reduced model's, else nan), ``roundoff`` (its round-off level, else nan) and
    ``method`` (``"rom"`` or ``"direct"``, as solved). Raw arrays: ``frequency_hz``, ``w<i>``
    (complex, frequencies x points), ``pressure``, ``load_amplitude``, ``factorizations``.
    """

    frequency_hz: Sequence[float]
    load: object
    plate_points: Sequence[tuple[float, float]] | None = None
    pressure_points: Sequence[tuple[float, float]] | None = None
    method: str = "auto"
    tol: float = 1e-8

    kind = "harmonic"

    def __post_init__(self) -> None:
        f = np.atleast_1d(np.asarray(self.frequency_hz, dtype=float))
        if f.ndim != 1 or f.size == 0 or not np.all(np.isfinite(f) & (f > 0)):
            raise ValueError(f"Harmonic.frequency_hz must be one or more frequencies > 0 Hz "
                             f"(valid range (0, inf) Hz), got {self.frequency_hz!r}")
        check_size("Harmonic.frequency_hz", f.size, "frequencies")
        object.__setattr__(self, "frequency_hz", tuple(float(x) for x in f))
        object.__setattr__(self, "plate_points",
                           _as_points("Harmonic.plate_points", self.plate_points))
        object.__setattr__(self, "pressure_points",
                           _as_points("Harmonic.pressure_points", self.pressure_points))
        if self.method not in ("auto", "rom", "direct"):
            raise ValueError(f"Harmonic.method must be one of 'auto', 'rom', 'direct', got "
                             f"{self.method!r}")
        _check_float("Harmonic.tol", self.tol, 0.0, 1e-2, "(relative)")
        if not hasattr(self.load, "amplitude"):
            raise TypeError(f"Harmonic.load must be a PointForce, OuterPressure or BaseMotion, "
                            f"got {type(self.load).__name__}")

    def request(self) -> dict:
        """The task's description for the point keys (the load by its type and fields)."""
        from .points import describe

        return {"kind": self.kind, "frequency_hz": list(self.frequency_hz),
                "load": describe(self.load),
                "plate_points": describe(self.plate_points),
                "pressure_points": describe(self.pressure_points),
                "method": self.method, "tol": float(self.tol)}

    def __call__(self, model) -> PointResult:
        """The sweep on ``model`` (a CoupledPanel) as table columns and raw arrays."""
        h = model.harmonic_response(
            list(self.frequency_hz), self.load,
            plate_points=None if self.plate_points is None else list(self.plate_points),
            pressure_points=(None if self.pressure_points is None
                             else list(self.pressure_points)),
            fields=False, method=self.method, tol=self.tol)
        f = np.asarray(h.frequency_hz, dtype=float)
        amp = abs(complex(h.load_amplitude))
        cols: dict[str, list] = {"frequency_hz": f.tolist()}
        unit = h.transfer_unit.replace("/", "_per_").lower()
        for i, wi in enumerate(h.w):
            wi = np.asarray(wi, dtype=complex)
            for k in range(wi.shape[1]):
                cols[f"w{i}_p{k}_re_m"] = wi[:, k].real.tolist()
                cols[f"w{i}_p{k}_im_m"] = wi[:, k].imag.tolist()
                cols[f"w{i}_p{k}_abs_m"] = np.abs(wi[:, k]).tolist()
                cols[f"transfer_w{i}_p{k}_abs_{unit}"] = (np.abs(wi[:, k]) / amp).tolist()
        p = np.asarray(h.p, dtype=complex)
        for k in range(p.shape[1]):
            cols[f"pressure_p{k}_re_pa"] = p[:, k].real.tolist()
            cols[f"pressure_p{k}_im_pa"] = p[:, k].imag.tolist()
        est, roundoff = h.error_estimate, h.roundoff
        cols["error_estimate"] = ([None] * f.size if est is None
                                  else np.asarray(est, dtype=float).tolist())
        cols["roundoff"] = ([None] * f.size if roundoff is None
                            else np.asarray(roundoff, dtype=float).tolist())
        cols["method"] = [str(h.method)] * f.size
        arrays = {"frequency_hz": f, "pressure": p,
                  "load_amplitude": np.asarray(complex(h.load_amplitude)),
                  "factorizations": np.asarray(int(h.factorizations))}
        for i, wi in enumerate(h.w):
            arrays[f"w{i}"] = np.asarray(wi, dtype=complex)
        if est is not None:
            arrays["error_estimate"] = np.asarray(est, dtype=float)
        if roundoff is not None:
            arrays["roundoff"] = np.asarray(roundoff, dtype=float)
        return PointResult(cols, arrays)


@dataclass(frozen=True)
class RigidResponse:
    """The characteristics of a rigid panel at each point: ``model.response()`` of a
    :class:`~skfem_narrowgap.reference.rigid.RigidPanel`.

    One row, the keys of :meth:`RigidPanelResponse.to_dict
    <skfem_narrowgap.reference.rigid.RigidPanelResponse.to_dict>`: ``f_vacuum_hz``,
    ``f_phase_hz``, ``xi_phase``, ``f_eig_hz``, ``f_damped_hz``, ``xi_eig`` (damping ratios,
    not %), ``f_amplitude_hz``, ``added_mass`` (kg, or kg m^2 for a rotation),
    ``omega_eig_re_rad_s``, ``omega_eig_im_rad_s`` (rad/s, ``exp(i omega t)``: Im > 0
    decays); the eigenvalue entries are nan when the mode is critically damped. SI units.
    """

    kind = "rigid"

    def request(self) -> dict:
        """The task's description for the point keys."""
        return {"kind": self.kind}

    def __call__(self, model) -> PointResult:
        """``model.response()`` as one table row; the eigenvalue as a raw array."""
        r = model.response()
        cols = {k: [v] for k, v in r.to_dict().items()}
        we = r.omega_eig
        return PointResult(cols, {"omega_eig": np.asarray(complex(np.nan, np.nan)
                                                          if we is None else we)})


def run_point(build: Callable, task: Callable, params: dict, key: str) -> dict:
    """Build the model of one point and run the task on it; never raises for the point's
    own errors.

    This is the function each worker runs (module level, so that it pickles by reference).

    Returns
    -------
    dict
        ``key``, ``params``, ``status`` (``"done"`` or ``"failed"``), ``seconds`` (wall time
        of the point, s), ``host``, ``pid``, ``warnings`` (their messages); when done
        ``columns`` and ``arrays`` (:class:`PointResult`); when failed ``error_type``,
        ``error`` (the message) and ``traceback`` (the text).
    """
    t0 = time.perf_counter()
    out = {"key": key, "params": dict(params), "host": socket.gethostname(),
           "pid": os.getpid()}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = task(build(dict(params)))
            if not isinstance(result, PointResult):
                raise TypeError(f"the task must return a PointResult, got "
                                f"{type(result).__name__}")
        except Exception as exc:  # a point's failure is a result: reported, never raised
            out.update(status="failed", error_type=type(exc).__name__, error=str(exc),
                       traceback=traceback.format_exc())
        else:
            out.update(status="done", columns=result.columns, arrays=result.arrays)
    seen = []
    for w in caught:
        text = f"{w.category.__name__}: {w.message}"
        if text not in seen:
            seen.append(text)
    out["warnings"] = seen
    out["seconds"] = time.perf_counter() - t0
    return out
