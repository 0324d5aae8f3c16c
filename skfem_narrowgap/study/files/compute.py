"""The ``[compute]`` table of a study file as a task: modes, a harmonic response or a rigid
panel's characteristics (:mod:`~skfem_narrowgap.study.tasks`).

SI units (the unit in the key's name), time dependence ``exp(i omega t)``. Every mistake is a
:class:`~skfem_narrowgap.study.files.keys.StudyFileError` naming the key, its value and what
is valid.
"""

from __future__ import annotations

import numpy as np

from ...coupled.loads import BaseMotion, OuterPressure, PointForce
from ..tasks import Harmonic, Modes, RigidResponse
from .keys import KeyChecker

__all__ = ["COMPUTE_KEYS", "LOAD_KEYS", "compute_task"]

#: The keys of ``[compute]`` that apply to each ``what``.
COMPUTE_KEYS = {
    "modes": ("what", "n_modes", "target_hz", "tol"),
    "rigid": ("what",),
    "harmonic": ("what", "frequency_hz", "force_at_m", "force_n", "outer_pressure_pa",
                 "base_motion_m", "plate_points_m", "pressure_points_m", "method", "tol"),
}
#: The loads of a harmonic response, one of which is given.
LOAD_KEYS = ("force_at_m", "outer_pressure_pa", "base_motion_m")


def _frequencies(c: KeyChecker, f) -> list[float]:
    """``compute.frequency_hz``: a list of frequencies (Hz), or ``{start, stop, count}``."""
    key = "compute.frequency_hz"
    if isinstance(f, dict):
        if set(f) != {"start", "stop", "count"}:
            raise c.fail(key, f, "must be a list of frequencies in Hz, or { start = F0, "
                                 "stop = F1, count = N } (equally spaced, F1 > F0 > 0)")
        f0 = c.number(f"{key}.start", f["start"], "Hz", 0.0, True)
        count = c.number(f"{key}.count", f["count"], "", 1, False, integer=True)
        c.size(f"{key}.count", count, count, "frequencies")
        if count == 1:
            c.number(f"{key}.stop", f["stop"], "Hz", f0, False)
        else:
            c.number(f"{key}.stop", f["stop"], "Hz", f0, True)
        return np.linspace(f0, f["stop"], count).tolist()
    if isinstance(f, list) and f:
        c.size(key, f"<a list of {len(f)}>", len(f), "frequencies")
        freqs = [c.number(f"{key}[{i}]", x, "Hz", 0.0, True) for i, x in enumerate(f)]
        if len(set(freqs)) != len(freqs):
            raise c.fail(key, f, "the frequencies must differ")
        return [float(x) for x in freqs]
    if f is None:
        raise c.missing(key, "what = 'harmonic' needs frequencies > 0 in Hz: a list, or "
                             "{ start = F0, stop = F1, count = N }")
    raise c.fail(key, f, "must be a non-empty list of frequencies > 0 in Hz, or "
                         "{ start = F0, stop = F1, count = N }")


def _load(c: KeyChecker, compute: dict):
    """The one load of a harmonic response (N, Pa or m)."""
    given = [k for k in LOAD_KEYS if k in compute]
    if len(given) != 1:
        raise c.error(f"what = 'harmonic' needs exactly one load: compute.force_at_m = "
                      f"[x, y] (m; with compute.force_n, default 1 N), "
                      f"compute.outer_pressure_pa (Pa) or compute.base_motion_m (m); got "
                      f"{', '.join(given) if given else 'none'}")
    if "force_n" in compute and given != ["force_at_m"]:
        raise c.fail("compute.force_n", compute["force_n"], "goes with compute.force_at_m "
                                                            "(a point force)")
    if given == ["force_at_m"]:
        amplitude = c.nonzero("compute.force_n", compute.get("force_n", 1.0), "N")
        return PointForce(c.point("compute.force_at_m", compute["force_at_m"]), amplitude)
    if given == ["outer_pressure_pa"]:
        return OuterPressure(c.nonzero("compute.outer_pressure_pa",
                                       compute["outer_pressure_pa"], "Pa"))
    return BaseMotion(c.nonzero("compute.base_motion_m", compute["base_motion_m"], "m"))


def compute_task(c: KeyChecker, compute: dict, what: str):
    """The task of the ``[compute]`` table ``compute`` for ``what`` (``"modes"``,
    ``"harmonic"`` or ``"rigid"``, checked before).

    Returns
    -------
    Modes, Harmonic or RigidResponse

    Raises
    ------
    StudyFileError
        A key that does not apply to ``what``, or a value out of range.
    """
    keys = COMPUTE_KEYS[what]
    for key in compute:
        if key not in keys:
            raise c.error(f"compute.{key} does not apply to what = {what!r}; its keys: "
                          f"{', '.join(keys)}")
    if what == "rigid":
        return RigidResponse()
    if what == "modes":
        n = c.number("compute.n_modes", compute.get("n_modes", 1), "", 1, False, integer=True)
        c.size("compute.n_modes", n, n, "modes")
        target = compute.get("target_hz")
        if target is not None:
            target = float(c.number("compute.target_hz", target, "Hz", 0.0, True))
        tol = c.tolerance("compute.tol", compute.get("tol", 1e-10), 1e-3)
        return Modes(n_modes=n, target_hz=target, tol=tol)
    freqs = _frequencies(c, compute.get("frequency_hz"))
    load = _load(c, compute)
    plate_points = compute.get("plate_points_m")
    pressure_points = compute.get("pressure_points_m")
    method = c.text("compute.method", compute.get("method", "auto"), ("auto", "rom", "direct"))
    tol = c.tolerance("compute.tol", compute.get("tol", 1e-8), 1e-2)
    return Harmonic(freqs, load,
                    plate_points=(None if plate_points is None
                                  else c.points("compute.plate_points_m", plate_points)),
                    pressure_points=(None if pressure_points is None
                                     else c.points("compute.pressure_points_m",
                                                   pressure_points)),
                    method=method, tol=tol)
