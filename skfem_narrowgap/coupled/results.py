"""Results of the coupled solvers: the harmonic response and the complex modes.

SI units, time dependence ``exp(i omega t)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["HarmonicResponse", "CoupledModes", "OverdampedModeError"]


@dataclass
class HarmonicResponse:
    """Harmonic response over a frequency sweep (``exp(i omega t)``).

    Attributes
    ----------
    frequency_hz : ndarray, shape (n_f,)
        Frequencies, Hz.
    displacement : list of ndarray or None
        Per plate, shape (n_f, plate.ndofs): DOFs (w in m, slopes in rad), absolute; None
        when the sweep was run with ``fields=False``.
    pressure : ndarray or None
        Shape (n_f, gap.basis.N): gap pressure DOFs, Pa.
    w : list of ndarray
        Per plate, shape (n_f, n_points): w (m) at that plate's ``plate_points``.
    p : ndarray
        Shape (n_f, n_points): pressure (Pa) at ``pressure_points``.
    load_unit : str
        Unit of the load amplitude (N, Pa or m): ``w`` / amplitude is the transfer function
        in m per that unit.
    seconds : float
        Wall time of the sweep, s.
    load_amplitude : complex
        Amplitude of the single load of the sweep (N, Pa or m; 1 for several loads), the
        divisor of :meth:`transfer`.
    """

    frequency_hz: np.ndarray
    displacement: list[np.ndarray] | None
    pressure: np.ndarray | None
    w: list[np.ndarray]
    p: np.ndarray
    load_unit: str
    seconds: float = 0.0
    load_amplitude: complex = 1.0

    def transfer(self, plate: int = 0) -> np.ndarray:
        """w at plate ``plate``'s points per unit load amplitude (m/N, m/Pa or m/m)."""
        return self.w[plate] / self.load_amplitude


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

    def select(self, indices) -> CoupledModes:
        """The modes ``indices`` (a sequence of positions) as a new :class:`CoupledModes`."""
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
            vacuum_mode=self.vacuum_mode[idx], vacuum_share=self.vacuum_share[idx])
