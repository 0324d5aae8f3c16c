"""Harmonic loads on coupled panels: a point force, a pressure on the outer face, base motion.

SI units, time dependence ``exp(i omega t)``; w positive in +z.
"""

from __future__ import annotations

import numbers
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .._checks import as_number_array, check_finite

if TYPE_CHECKING:
    from .system import CoupledSystem

__all__ = ["PointForce", "OuterPressure", "BaseMotion", "omega_squared"]


def omega_squared(omega: complex) -> complex:
    """``omega^2`` (rad^2/s^2): the factor of a base motion's inertia load."""
    return omega * omega


def _check_amplitude(name: str, value, unit: str) -> None:
    """Raise unless ``value`` is one finite, nonzero (real or complex) number: the transfer
    functions are the response divided by it."""
    arr = as_number_array(name, value)  # TypeError for "1", True, None
    if arr.ndim != 0:
        raise ValueError(f"{name} must be one number ({unit}), got {value!r}")
    if not np.isfinite(arr) or arr == 0:
        raise ValueError(f"{name} must be a finite, nonzero number ({unit}; complex for a "
                         f"phase; valid: 0 < |{name.split('.')[-1]}| < inf), got {value!r}: "
                         "the transfer functions divide the response by it")


@dataclass(frozen=True)
class PointForce:
    """A harmonic point force ``amplitude`` (N, +w direction) at ``xy`` (m) on plate ``plate``.

    The load vector is the plate basis evaluated at the point (the point need not be a
    vertex; it must lie on the plate, up to round-off at its boundary). With unit amplitude the
    probe responses are transfer functions in m/N and Pa/N.

    Raises
    ------
    ValueError
        At construction: ``xy`` is not a finite real point (x, y), or ``amplitude`` is zero or
        not finite (complex amplitudes are allowed). When the load is applied: ``xy`` lies off
        the plate (the message gives its distance to the plate mesh).
    """

    xy: tuple[float, float]
    amplitude: complex = 1.0
    plate: int = 0

    unit = "N"

    def __post_init__(self) -> None:
        raw = as_number_array("PointForce.xy", self.xy)
        if np.iscomplexobj(raw) or raw.shape != (2,):
            raise ValueError(f"PointForce.xy must be a point (x, y) of two real numbers in m, "
                             f"got {self.xy!r}")
        check_finite("PointForce.xy", raw)
        _check_amplitude("PointForce.amplitude", self.amplitude, "N")

    def vector(self, panel: CoupledSystem, i: int, omega: complex) -> np.ndarray:
        pt = np.asarray(self.xy, dtype=float)
        row = panel.plates[i].face.probes(pt[:, None], "PointForce.xy", f"the mesh of plate {i}")
        return self.amplitude * np.asarray(row.todense()).ravel()


@dataclass(frozen=True)
class OuterPressure:
    """A pressure ``p`` (Pa) on the outer face of plate ``plate`` (the face away from the gap).

    ``p`` is a number (uniform) or a function ``p(x, y)`` of the coordinates (m, arrays in,
    arrays out, complex allowed for a phase). A positive pressure pushes the plate towards
    the gap, i.e. in the direction ``-sigma`` (``-w`` for a plate over a wall): the load vector
    is ``-sigma int p w_j dA``. With unit amplitude the responses are in m/Pa and Pa/Pa.

    A number ``p`` must be finite and nonzero (complex allowed): the transfer functions divide
    by it (``ValueError`` at construction otherwise); for a function the amplitude is 1.
    """

    p: complex | Callable = 1.0
    plate: int = 0

    unit = "Pa"

    def __post_init__(self) -> None:
        if not callable(self.p):
            _check_amplitude("OuterPressure.p", self.p, "Pa")

    @property
    def amplitude(self) -> complex:
        return self.p if isinstance(self.p, numbers.Number) else 1.0

    def vector(self, panel: CoupledSystem, i: int, omega: complex) -> np.ndarray:
        f = panel.plates[i].face.pressure_load(self.p, name="OuterPressure.p")
        return -panel.sides[i] * f


@dataclass(frozen=True)
class BaseMotion:
    """Harmonic motion of the base: wall, plate supports and spring anchors translate rigidly
    in +z by ``amplitude`` (m).

    Solved in coordinates relative to the base (the gap opening is the relative motion), with
    the inertia load ``omega^2 M_s r amplitude`` (``r``: w = 1 on the plate); the displacements
    returned are absolute (relative plus base), so with unit amplitude the probe responses
    are the transmissibility (m/m) and the pressure per base displacement (Pa/m).

    ``amplitude`` must be finite and nonzero (complex allowed): the transfer functions divide by
    it (``ValueError`` at construction otherwise).
    """

    amplitude: complex = 1.0

    unit = "m"

    def __post_init__(self) -> None:
        _check_amplitude("BaseMotion.amplitude", self.amplitude, "m")

    def vector(self, panel: CoupledSystem, i: int, omega: complex) -> np.ndarray:
        return omega**2 * self.amplitude * (panel.mass_matrices[i] @ panel.rigid_modes[i])
