"""The result of a complex-mode search of a coupled system (:class:`CoupledModes`) and the
error of a mode that is overdamped. SI units, time dependence ``exp(i omega t)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np

from ..tables import complex_columns, format_table, jsonable, write_csv

__all__ = ["CoupledModes", "OverdampedModeError"]


class OverdampedModeError(RuntimeError):
    """A requested mode is overdamped: its roots lie on the imaginary omega axis, and it has
    no oscillatory eigenvalue (no frequency, no damping ratio below 1)."""


@dataclass
class CoupledModes:
    """Complex eigenmodes of a :class:`~skfem_narrowgap.coupled.panel.CoupledPanel`.

    All arrays run over the modes, sorted by ``frequency_hz``. SI units, ``exp(i omega t)``.

    Attributes
    ----------
    omega : ndarray of complex
        Eigenvalues, rad/s; Im > 0 for decaying modes.
    frequency_hz : ndarray
        ``|omega| / 2 pi``, Hz.
    damped_frequency_hz : ndarray
        ``Re omega / 2 pi``, Hz.
    damping_ratio : ndarray
        ``Im omega / |omega|`` (dimensionless; times 100 for percent).
    vacuum_frequency_hz : ndarray
        Frequency of the vacuum mode with the largest share of each coupled mode's plate
        motion (``vacuum_share``), Hz.
    generalized_mass : ndarray
        ``m_gen`` of that vacuum mode at unit mean-square w, kg (the panel mass for a uniform
        panel without point masses).
    added_mass : ndarray
        Generalized added mass ``m_gen (omega_vac^2 / |omega|^2 - 1)``, kg (module docstring).
    plate_shapes : list of ndarray
        Per plate, shape (plate.ndofs, n_modes): complex DOF vectors (w in m), unit mean-square
        w over the plate area, largest w real positive.
    pressure_shapes : ndarray
        Shape (gap.basis.N, n_modes): the gap pressure of each mode shape, Pa (per unit
        RMS displacement).
    shear_wave_number : ndarray or None
        ``s = h0 sqrt(rho0 |omega| / mu)`` at each eigenfrequency (uniform gap), else None.
    residual : ndarray
        Relative residual ``|D T D y| / (|D T D|_F |y|)`` of the diagonally scaled operator
        (``x = D y``, ``D = |diag T|^(-1/2)``) at the returned pair.
    omega_change : ndarray
        ``|omega_k - omega_(k-1)| / |omega_k|`` of the last iteration: <= ``tol``, or, for a
        stiff plate whose eigenvalue stagnates at round-off before reaching ``tol``, the
        rounding noise attained (then below the rounding bound of the Rayleigh functional).
    iterations : ndarray of int
        Full-problem iterations (one sparse LU each).
    omega_reduced : ndarray of complex
        The starting values from the vacuum-mode reduction, rad/s.
    tol : float
        The tolerance the eigenvalues were converged to.
    vacuum_mode : ndarray of int
        Position of that vacuum mode among the vacuum modes of the plate(s), ascending in
        frequency (0: the fundamental).
    vacuum_share : ndarray
        Share of that vacuum mode in the coupled plate motion, ``|phi_j^T M u|^2 /
        sum_i |phi_i^T M u|^2`` (1 for a mode that keeps its vacuum shape; small for a root
        of the gap's own acoustics, whose added mass then means little).
    panel_fingerprint : str or None
        :attr:`CoupledPanel.fingerprint
        <skfem_narrowgap.coupled.panel.CoupledPanel.fingerprint>` of the panel whose modes
        these are, checked by :func:`~skfem_narrowgap.io.export.write_modes`; None (not
        checked) when unknown. Kept by :meth:`select`.
    """

    omega: np.ndarray
    vacuum_frequency_hz: np.ndarray
    generalized_mass: np.ndarray
    plate_shapes: list[np.ndarray]
    pressure_shapes: np.ndarray
    shear_wave_number: np.ndarray | None
    residual: np.ndarray
    omega_change: np.ndarray
    iterations: np.ndarray
    omega_reduced: np.ndarray
    tol: float
    vacuum_mode: np.ndarray
    vacuum_share: np.ndarray
    panel_fingerprint: str | None = None

    @property
    def frequency_hz(self) -> np.ndarray:
        """``|omega| / 2 pi``, Hz."""
        return np.abs(self.omega) / (2 * np.pi)

    @property
    def damped_frequency_hz(self) -> np.ndarray:
        """``Re omega / 2 pi``, Hz."""
        return self.omega.real / (2 * np.pi)

    @property
    def damping_ratio(self) -> np.ndarray:
        """``Im omega / |omega|``, dimensionless."""
        return self.omega.imag / np.abs(self.omega)

    @property
    def added_mass(self) -> np.ndarray:
        """Generalized added mass ``m_gen (omega_vac^2 / |omega|^2 - 1)``, kg."""
        return self.generalized_mass * ((self.vacuum_frequency_hz / self.frequency_hz) ** 2
                                        - 1.0)

    def __len__(self) -> int:
        return len(self.omega)

    # ---------------------------------------------------------------- reading the results
    _REPR_ROWS = 20

    def __repr__(self) -> str:
        """One line per mode: frequency and damped frequency (Hz, 6 significant digits),
        damping (%, 4 significant digits), added mass (kg, 5 significant digits), vacuum
        frequency (Hz, 6 digits), vacuum mode index and vacuum share (3 decimals). With more
        than 20 modes, the first 15 and the last 4 (all in :meth:`to_csv`)."""
        n = len(self)
        head = f"CoupledModes: {n} mode{'s' if n != 1 else ''} (tol {self.tol:.3g})"
        if n == 0:
            return head
        f, fd, xi = self.frequency_hz, self.damped_frequency_hz, self.damping_ratio
        ma, fv = self.added_mass, self.vacuum_frequency_hz
        idx = list(range(n)) if n <= self._REPR_ROWS else [*range(15), None,
                                                             *range(n - 4, n)]
        rows = ["..." if i is None else
                (i, f[i], fd[i], 100 * xi[i], ma[i], fv[i], int(self.vacuum_mode[i]),
                 self.vacuum_share[i]) for i in idx]
        table = format_table(
            ["mode", "f (Hz)", "f_damped (Hz)", "damping (%)", "added mass (kg)",
             "f_vacuum (Hz)", "vacuum mode", "vacuum share"], rows,
            ["d", ".6g", ".6g", ".4g", ".5g", ".6g", "d", ".3f"])
        return f"{head}\n{table}"

    def _columns(self) -> dict[str, np.ndarray | None]:
        cols: dict[str, np.ndarray | None] = {
            "mode": np.arange(len(self)),
            "frequency_hz": self.frequency_hz,
            "damped_frequency_hz": self.damped_frequency_hz,
            "damping_ratio": self.damping_ratio,
            "added_mass_kg": self.added_mass,
            "vacuum_frequency_hz": np.asarray(self.vacuum_frequency_hz, dtype=float),
            "vacuum_mode": np.asarray(self.vacuum_mode, dtype=int),
            "vacuum_share": np.asarray(self.vacuum_share, dtype=float),
            "generalized_mass_kg": np.asarray(self.generalized_mass, dtype=float),
        }
        cols.update(complex_columns("omega", self.omega, "rad_s"))
        cols["shear_wave_number"] = (None if self.shear_wave_number is None
                                     else np.asarray(self.shear_wave_number, dtype=float))
        cols["residual"] = np.asarray(self.residual, dtype=float)
        cols["omega_change"] = np.asarray(self.omega_change, dtype=float)
        cols["iterations"] = np.asarray(self.iterations, dtype=int)
        cols.update(complex_columns("omega_reduced", self.omega_reduced, "rad_s"))
        return cols

    def to_dict(self) -> dict:
        """The per-mode numbers as plain, JSON-ready Python objects, without the mode shapes
        (``plate_shapes``, ``pressure_shapes``: write those with
        :func:`~skfem_narrowgap.io.export.write_modes`).

        Returns
        -------
        dict
            ``n_modes``, ``tol``, and one list over the modes for each column of
            :meth:`to_csv` (same keys, same units). Complex values are split into ``_re`` /
            ``_im`` keys (``omega_re_rad_s``, ``omega_im_rad_s``, ...); ``shear_wave_number``
            is None for a non-uniform gap; non-finite numbers are None, so
            ``json.dumps(d, allow_nan=False)`` works.
        """
        return jsonable({"n_modes": len(self), "tol": float(self.tol), **self._columns()})

    def to_csv(self, path: str | PathLike) -> Path:
        """Write one row per mode to the CSV file ``path``; returns its Path.

        Columns: ``mode`` (position), ``frequency_hz``, ``damped_frequency_hz`` (Hz),
        ``damping_ratio`` (dimensionless, not %), ``added_mass_kg``, ``vacuum_frequency_hz``
        (Hz), ``vacuum_mode``, ``vacuum_share``, ``generalized_mass_kg``, ``omega_re_rad_s``,
        ``omega_im_rad_s`` (rad/s, ``exp(i omega t)``), ``shear_wave_number`` (``nan`` for a
        non-uniform gap), ``residual``, ``omega_change``, ``iterations``,
        ``omega_reduced_re_rad_s``, ``omega_reduced_im_rad_s``. The mode shapes are not
        written. NaN is written ``nan``; read back with
        ``numpy.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)``.
        """
        return write_csv(path, self._columns(), n_rows=len(self))

    def select(self, indices) -> CoupledModes:
        """The modes ``indices`` (a sequence of positions; negative ones count from the end)
        as a new :class:`CoupledModes`, e.g. ``modes.select([0])`` for the first mode alone
        (to export it: ``write_modes(prefix, panel, modes.select([0]))``)."""
        idx = np.asarray(indices, dtype=int)
        if idx.ndim != 1 or (idx.size and (idx.min() < -len(self) or idx.max() >= len(self))):
            raise ValueError(f"indices must be positions in [0, {len(self) - 1}], got "
                             f"{indices!r}")

        def pick(a):
            return None if a is None else a[idx]

        return CoupledModes(
            omega=self.omega[idx], vacuum_frequency_hz=self.vacuum_frequency_hz[idx],
            generalized_mass=self.generalized_mass[idx],
            plate_shapes=[u[:, idx] for u in self.plate_shapes],
            pressure_shapes=self.pressure_shapes[:, idx],
            shear_wave_number=pick(self.shear_wave_number), residual=self.residual[idx],
            omega_change=self.omega_change[idx], iterations=self.iterations[idx],
            omega_reduced=self.omega_reduced[idx], tol=self.tol,
            vacuum_mode=self.vacuum_mode[idx], vacuum_share=self.vacuum_share[idx],
            panel_fingerprint=self.panel_fingerprint)
