"""A rigid panel on springs loaded by its gap: eigenfrequency, damping, added mass, FRF.

Solver-level code: it knows a mass, a stiffness and a callable gap load, no meshes and no gas.
The gap load may come from the analytical series
(:mod:`skfem_narrowgap.reference.analytical`) or from the finite element gap; both give the
generalized air force per unit generalized displacement, ``Z(omega)``.

Conventions
-----------
Time dependence ``exp(i omega t)``; the generalized displacement ``q`` (heave w in m, or
rotation alpha in rad) opens the gap when positive; the air load on the panel in the
direction of ``q`` is ``Z(omega) q``. The equation of motion is

    D(omega) q = F_ext,   D(omega) = K - omega^2 m - Z(omega),

with ``D`` the dynamic stiffness. A lossless incompressible gap has ``Z = omega^2 m_a``
(``m_a`` > 0, the added mass); viscous losses make ``Im Z < 0`` (``Im D > 0``).

Definitions of the reported quantities
--------------------------------------
* complex eigenfrequency: the root ``omega_e`` of ``D(omega_e) = 0`` with ``Re omega_e > 0``
  continued from the vacuum root ``sqrt(K/m)`` (the free vibration ``exp(i omega_e t)``
  decays for ``Im omega_e > 0``); ``f_eig = |omega_e| / (2 pi)`` (the undamped natural
  frequency of an equivalent single-degree-of-freedom system, comparable with phase
  resonance), ``f_damped = Re omega_e / (2 pi)``, and the damping ratio
  ``xi_eig = Im omega_e / |omega_e|``;
* phase resonance ``f_phase``: the real frequency where the response lags the force by 90
  degrees, ``Re D = 0`` (what the experiments of Tables I and II measured). There the
  stiffness balances the total inertia, so the added mass (or inertia) is
  ``m_a = K / omega_p^2 - m = Re Z(omega_p) / omega_p^2``, and the damping ratio of the
  equivalent viscously damped system is ``xi_phase = Im D(omega_p) / (2 K)``;
* amplitude resonance ``f_amp``: the real frequency of the largest ``|1 / D|`` (the peak of
  the force-to-displacement FRF); it moves below ``f_phase`` as damping grows and
  disappears (reported as None) when the FRF has no interior maximum.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .._checks import check_positive
from ..tables import complex_columns, format_table, format_value, jsonable, write_csv

__all__ = ["RigidPanel", "RigidPanelResponse", "CriticalDampingError"]


class CriticalDampingError(RuntimeError):
    """The mode is (over)critically damped: no complex root with Re omega > 0 exists."""


#: The name and unit of the added mass for each motion of the panel.
_ADDED = {"translation": ("added mass", "kg"), "rotation": ("added inertia", "kg m^2")}


def _check_motion(motion) -> None:
    if motion not in _ADDED:
        raise ValueError(f"motion must be one of {list(_ADDED)}, got {motion!r} (translation: "
                         "mass in kg, stiffness in N/m; rotation: inertia in kg m^2, stiffness "
                         "in N m/rad)")


@dataclass(frozen=True)
class RigidPanelResponse:
    """Dynamic characteristics of a rigid panel with its gap (see the module docstring).

    Frequencies in Hz, damping ratios dimensionless (not percent), added mass in kg for a
    translating panel, added inertia in kg m^2 for a rotating one (``motion``: the
    :class:`RigidPanel`'s, ``"translation"`` or ``"rotation"``). The eigenvalue entries are
    None when the mode is critically damped or overdamped (:class:`CriticalDampingError`).
    """

    f_vacuum_hz: float
    f_phase_hz: float
    xi_phase: float
    f_eig_hz: float | None
    f_damped_hz: float | None
    xi_eig: float | None
    f_amplitude_hz: float | None
    added_mass: float
    omega_eig: complex | None
    motion: str = "translation"

    def __post_init__(self) -> None:
        _check_motion(self.motion)

    def _columns(self) -> dict:
        we = self.omega_eig
        cols = {"f_vacuum_hz": self.f_vacuum_hz, "f_phase_hz": self.f_phase_hz,
                "xi_phase": self.xi_phase, "f_eig_hz": self.f_eig_hz,
                "f_damped_hz": self.f_damped_hz, "xi_eig": self.xi_eig,
                "f_amplitude_hz": self.f_amplitude_hz, "added_mass": self.added_mass}
        parts = complex_columns("omega_eig", None if we is None else [we], "rad_s")
        cols.update({k: None if v is None else float(v[0]) for k, v in parts.items()})
        return cols

    def __repr__(self) -> str:
        """A table of the characteristics: frequencies in Hz (6 significant digits), damping
        ratios in percent (4 significant digits), the added mass in kg (translation) or the
        added inertia in kg m^2 (rotation; 5 significant digits); ``-`` where the eigenvalue
        does not exist."""
        def pct(x: float | None) -> float | None:
            return None if x is None else 100 * x

        rows = [("vacuum frequency", self.f_vacuum_hz, "Hz"),
                ("phase resonance", self.f_phase_hz, "Hz"),
                ("damping at phase resonance", pct(self.xi_phase), "%"),
                ("eigenfrequency |omega_e|/2pi", self.f_eig_hz, "Hz"),
                ("damped eigenfrequency", self.f_damped_hz, "Hz"),
                ("damping ratio (eigenvalue)", pct(self.xi_eig), "%"),
                ("amplitude resonance", self.f_amplitude_hz, "Hz"),
                (_ADDED[self.motion][0], self.added_mass, _ADDED[self.motion][1])]
        digits = {"Hz": ".6g", "%": ".4g"}
        cells = [(name, format_value(v, digits.get(unit, ".5g")), unit)
                 for name, v, unit in rows]
        return "RigidPanelResponse\n" + format_table(["quantity", "value", "unit"], cells,
                                                    align="<><")

    def to_dict(self) -> dict:
        """The characteristics as plain, JSON-ready Python objects.

        Keys are the field names but ``motion`` (units in their suffixes; ``xi_*``
        dimensionless, not %; ``added_mass`` in kg, or kg m^2 for a rotating panel, hence no
        suffix), with ``omega_eig`` split into ``omega_eig_re_rad_s`` and
        ``omega_eig_im_rad_s`` (rad/s, ``exp(i omega t)``). Missing values (a critically
        damped mode) and non-finite numbers are None, so ``json.dumps(d, allow_nan=False)``
        works.

        Examples
        --------
        >>> from skfem_narrowgap import RigidPanelResponse
        >>> r = RigidPanelResponse(f_vacuum_hz=10.0, f_phase_hz=4.0, xi_phase=1.2,
        ...                        f_eig_hz=None, f_damped_hz=None, xi_eig=None,
        ...                        f_amplitude_hz=None, added_mass=15.25, omega_eig=None)
        >>> r.to_dict()["xi_phase"], r.to_dict()["omega_eig_re_rad_s"]
        (1.2, None)
        >>> print(r)
        RigidPanelResponse
          quantity                      value  unit
          vacuum frequency                 10  Hz
          phase resonance                   4  Hz
          damping at phase resonance      120  %
          eigenfrequency |omega_e|/2pi      -  Hz
          damped eigenfrequency             -  Hz
          damping ratio (eigenvalue)        -  %
          amplitude resonance               -  Hz
          added mass                    15.25  kg
        """
        return jsonable(self._columns())

    def to_csv(self, path: str | PathLike) -> Path:
        """Write the keys of :meth:`to_dict` as a header and one row to the CSV file ``path``
        (missing values as ``nan``); returns its Path."""
        return write_csv(path, {k: [v] for k, v in self._columns().items()})


@dataclass
class RigidPanel:
    """Rigid panel (mass or inertia ``mass``) on springs (``stiffness``) with a gap load.

    Parameters
    ----------
    mass : float
        Mass, kg (translation) or mass moment of inertia, kg m^2 (rotation); > 0.
    stiffness : float
        Total spring stiffness, N/m or N m/rad; > 0.
    gap_load : callable
        ``Z(omega) -> complex``: generalized air force per unit generalized displacement
        (N/m or N m/rad), ``exp(i omega t)``. Must accept complex ``omega`` (analytic
        continuation) for the eigenfrequency.
    motion : {"translation", "rotation"}
        What the generalized displacement is: a heave in m (default; ``mass`` in kg) or a
        rotation in rad (``mass`` an inertia in kg m^2); names the added mass (kg) or added
        inertia (kg m^2) of :meth:`response`.
    """

    mass: float
    stiffness: float
    gap_load: Callable[[complex], complex]
    motion: str = "translation"

    def __post_init__(self) -> None:
        _check_motion(self.motion)
        check_positive("mass", self.mass, "kg (or kg m^2)")
        check_positive("stiffness", self.stiffness, "N/m (or N m/rad)")
        if not callable(self.gap_load):
            raise TypeError(f"gap_load must be callable Z(omega), got {self.gap_load!r}")
        self._arrays: bool | None = None  # does gap_load take arrays? (known after a call)

    @classmethod
    def from_vacuum_frequency(
        cls, mass: float, f_vacuum_hz: float, gap_load: Callable[[complex], complex],
        motion: str = "translation",
    ) -> RigidPanel:
        """Panel whose stiffness gives the vacuum frequency ``f_vacuum_hz`` (Hz)."""
        check_positive("mass", mass, "kg (or kg m^2)")
        check_positive("f_vacuum_hz", f_vacuum_hz, "Hz")
        return cls(mass, mass * (2 * math.pi * f_vacuum_hz) ** 2, gap_load, motion)

    @property
    def omega_vacuum(self) -> float:
        """Vacuum angular frequency sqrt(K/m), rad/s."""
        return math.sqrt(self.stiffness / self.mass)

    def load(self, omega: complex) -> complex:
        """``Z(omega)`` of :attr:`gap_load` as a complex number, checked: ``ValueError``
        naming the frequency when it is not a finite number (a NaN would stop the root
        searches with a message that names neither)."""
        z = self.gap_load(omega)
        try:
            value = complex(z) if not isinstance(z, str | bytes) else None
        except (TypeError, ValueError):
            value = None
        if value is not None and cmath.isfinite(value):
            return value
        om = complex(omega)
        at = f"{om.real:.6g}" if om.imag == 0 else f"{om:.6g}"
        if value is None:
            raise TypeError(f"gap_load(omega) must return a number (N/m per unit motion, "
                            f"exp(i omega t)), got {type(z).__name__} {z!r} at omega = {at} "
                            f"rad/s")
        raise ValueError(f"gap_load(omega) returned {value} at omega = {at} rad/s "
                         f"(f = {abs(om) / (2 * math.pi):.6g} Hz): the gap load "
                         f"must be a finite number at every frequency the panel is "
                         f"evaluated at (real ones for the resonances, complex ones for "
                         f"the eigenfrequency)")

    def dynamic_stiffness(self, omega: complex) -> complex:
        """``D(omega) = K - omega^2 m - Z(omega)`` (N/m or N m/rad)."""
        return self.stiffness - omega**2 * self.mass - self.load(omega)

    def _loads(self, omega: np.ndarray) -> np.ndarray:
        """``Z`` on a 1-D array of (real or complex) frequencies: one call to ``gap_load``
        when it accepts arrays (the series do), else one checked call per frequency (which
        names a non-finite value); a load that refused an array is not offered one again."""
        if self._arrays is not False:
            try:
                z = np.asarray(self.gap_load(omega), dtype=complex)
            except (TypeError, ValueError):
                z = None
            if z is not None and z.shape == omega.shape and np.all(np.isfinite(z)):
                self._arrays = True
                return z
            if not self._arrays:
                self._arrays = False
        return np.array([self.load(w) for w in omega])

    def _dynamic_stiffness_array(self, omega: np.ndarray) -> np.ndarray:
        """``D`` on a 1-D array of real frequencies (:meth:`_loads`)."""
        return self.stiffness - omega**2 * self.mass - self._loads(omega)

    def receptance(self, omega) -> np.ndarray:
        """Force-to-displacement FRF ``q / F_ext = 1 / D(omega)`` at real ``omega`` (rad/s)."""
        om = np.atleast_1d(np.asarray(omega, dtype=float))
        check_positive("omega", om, "rad/s")
        out = 1.0 / self._dynamic_stiffness_array(om)
        return out[0] if np.ndim(omega) == 0 else out

    def added_mass(self, omega: float) -> float:
        """``Re Z(omega) / omega^2`` at real ``omega`` (rad/s): kg, or kg m^2 for rotation."""
        check_positive("omega", omega, "rad/s")
        return self.load(omega).real / omega**2

    # ---------------------------------------------------------------- resonances
    def phase_resonance(self) -> float:
        """Lowest real angular frequency (rad/s) where ``Re D(omega) = 0``."""
        w0 = self.omega_vacuum
        grid = w0 * np.logspace(-3, 1, 81)
        values = self._dynamic_stiffness_array(grid).real
        change = np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]
        if change.size == 0:
            raise RuntimeError(
                "no phase resonance (Re D = 0) between 1e-3 and 10 times the vacuum "
                f"frequency {w0 / (2 * math.pi):.4g} Hz"
            )
        i = change[0]
        return brentq(
            lambda w: self.dynamic_stiffness(w).real, grid[i], grid[i + 1], xtol=1e-14 * w0
        )

    def amplitude_resonance(self) -> float | None:
        """Real angular frequency (rad/s) of the FRF peak ``max |1/D|``; None if none."""
        w0 = self.omega_vacuum
        grid = w0 * np.logspace(-3, 1, 81)
        mag = np.abs(self._dynamic_stiffness_array(grid))
        i = int(np.argmin(mag))
        if i == 0 or i == grid.size - 1:
            return None
        # |D|^2 is flat at its minimum, so minimizing it locates the peak to sqrt(eps) only;
        # its slope 2 Re(conj(D) D') crosses zero there and is found to round-off
        def slope(w: float) -> float:
            h = 1e-6 * w
            dD = (self.dynamic_stiffness(w + h) - self.dynamic_stiffness(w - h)) / (2 * h)
            return (self.dynamic_stiffness(w).conjugate() * dD).real

        lo, hi = grid[i - 1], grid[i + 1]
        if slope(lo) < 0 < slope(hi):
            return brentq(slope, lo, hi, xtol=1e-14 * w0)
        res = minimize_scalar(
            lambda lw: abs(self.dynamic_stiffness(math.exp(lw))),
            bracket=(math.log(grid[i - 1]), math.log(grid[i]), math.log(grid[i + 1])),
            tol=1e-12,
        )
        return math.exp(res.x)

    @staticmethod
    def _newton(pair: Callable[[complex, float], np.ndarray], z: complex, scale: float,
                tol: float = 1e-13, maxiter: int = 50, ftol: float = 1e-9) -> complex | None:
        """Newton's method on an analytic f from ``pair(z, h) = (f(z), f(z + h))``: a
        one-sided difference in any direction gives f' to ~1e-8, which keeps the
        convergence all but quadratic, and both values come from one call of the gap load
        (:meth:`_loads`; two scalar calls for a load that takes no arrays)."""
        h = 1e-8 * abs(z)
        fz, fzh = pair(z, h)
        for _ in range(maxiter):
            dfz = (fzh - fz) / h
            if dfz == 0:
                return None
            step = fz / dfz
            z -= step
            if not cmath.isfinite(z):
                return None
            h = 1e-8 * abs(z)
            fz, fzh = pair(z, h)
            if abs(step) < tol * abs(z) and abs(fz) < ftol * scale:
                return complex(z)
        return None

    def eigenfrequency(self) -> complex:
        """Complex eigenfrequency (rad/s): the root of ``D(omega) = 0`` (module docstring).

        Raises :class:`CriticalDampingError` when the root reaches the imaginary axis.

        The root is followed from the vacuum frequency by continuation in the gap load,
        ``K - omega^2 m - t Z(omega) = 0`` for t from 0 to 1, with Newton's method at each
        step (step halved when Newton fails). This follows the physical branch up to
        near-critical damping, where Newton from a guess alone may jump to another root.
        """
        k, m = self.stiffness, self.mass
        z = complex(self.omega_vacuum)
        t, dt = 0.0, 0.125
        prev: tuple[float, complex] | None = None
        while t < 1.0:
            t_new = min(1.0, t + dt)

            def pair(w: complex, h: float, tt: float = t_new) -> np.ndarray:
                om = np.array([w, w + h])
                return k - om**2 * m - tt * self._loads(om)

            guess = z
            if prev is not None:  # linear predictor in t
                guess = z + (z - prev[1]) * (t_new - t) / (t - prev[0])
            # the intermediate steps only guide the continuation: a loose tolerance
            final = t_new == 1.0
            root = self._newton(pair, guess, k, tol=1e-13 if final else 1e-7,
                                ftol=1e-9 if final else 1e-5)
            if root is None or root.real <= 1e-9 * abs(root):
                dt /= 2
                if dt < 1e-6:
                    if z.real < 1e-2 * abs(z) or (root is not None and root.real <= 0):
                        raise CriticalDampingError(
                            "the mode reaches critical damping: its complex eigenfrequency "
                            f"meets the imaginary axis (omega = {z:.6g} rad/s at {100 * t:.3g} % "
                            "of the gap load); there is no oscillatory eigenfrequency"
                        )
                    raise RuntimeError(
                        f"eigenfrequency continuation failed at {100 * t:.3g} % of the gap load "
                        f"(omega = {z:.6g} rad/s)"
                    )
                continue
            prev = (t, z)
            t, z = t_new, root
            dt = min(2 * dt, 0.5)
        return z

    def phase_and_eigenvalue(self) -> tuple[float, float, complex | None]:
        """The phase resonance ``omega_p`` (rad/s), the damping ratio there ``xi_phase =
        Im D(omega_p) / 2K`` and the complex eigenfrequency (rad/s, ``exp(i omega t)``; None
        when the mode is critically damped or overdamped): :meth:`response` without the
        amplitude resonance (about a third of its gap loads)."""
        wp = self.phase_resonance()
        xi_p = self.dynamic_stiffness(wp).imag / (2 * self.stiffness)
        try:
            we = self.eigenfrequency()
        except CriticalDampingError:
            we = None
        return wp, xi_p, we

    def response(self) -> RigidPanelResponse:
        """All characteristics of :class:`RigidPanelResponse` (definitions in the module)."""
        wp, xi_p, we = self.phase_and_eigenvalue()
        wa = self.amplitude_resonance()
        two_pi = 2 * math.pi
        return RigidPanelResponse(
            f_vacuum_hz=self.omega_vacuum / two_pi,
            f_phase_hz=wp / two_pi,
            xi_phase=xi_p,
            f_eig_hz=None if we is None else abs(we) / two_pi,
            f_damped_hz=None if we is None else we.real / two_pi,
            xi_eig=None if we is None else we.imag / abs(we),
            f_amplitude_hz=None if wa is None else wa / two_pi,
            added_mass=self.stiffness / wp**2 - self.mass,
            omega_eig=we,
            motion=self.motion,
        )
