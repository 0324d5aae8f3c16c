"""Results of the coupled solvers: the harmonic response and the complex modes.

SI units, time dependence ``exp(i omega t)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np

from ..tables import complex_columns, format_table, jsonable, write_csv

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
    panel_fingerprint : str or None
        :attr:`CoupledPanel.fingerprint
        <skfem_narrowgap.coupled.panel.CoupledPanel.fingerprint>` of the panel that computed
        the sweep (meshes, elements, DOF maps), checked by
        :func:`~skfem_narrowgap.io.export.write_response`; None (not checked) for a response
        built by hand.
    error_estimate : ndarray or None
        Per frequency, the estimated relative error of the outputs (of the state without
        outputs) that the reduced model adds (``method="rom"``,
        :mod:`skfem_narrowgap.solvers.rom`), or the scaled residual of a frequency solved
        directly; None when not computed (``method="direct"``).
    method : str
        ``"rom"`` or ``"direct"``: how the sweep was solved.
    factorizations : int
        Sparse LU factorizations the sweep made.
    roundoff : ndarray or None
        Per frequency, the round-off level of the factorized operator (eps times a condition
        estimate; reduced sweep only): errors below it are those of any double-precision
        solve, reduced or direct, and not part of ``error_estimate``.
    hold_down_forces : dict of str to ndarray, or None
        A stack's hold-down forces (``hold_down_forces=True``), N, shape (n_f, n_points):
        rigid hold-downs ``"plate i"``, the reaction on plate i (+z); spring hold-downs per
        interface (``"base-0"``, ``"0-1"``, ...) the spring force, tension positive.
    """

    frequency_hz: np.ndarray
    displacement: list[np.ndarray] | None
    pressure: np.ndarray | None
    w: list[np.ndarray]
    p: np.ndarray
    load_unit: str
    seconds: float = 0.0
    load_amplitude: complex = 1.0
    panel_fingerprint: str | None = None
    error_estimate: np.ndarray | None = None
    method: str = "direct"
    factorizations: int = 0
    roundoff: np.ndarray | None = None
    hold_down_forces: dict[str, np.ndarray] | None = None

    def transfer(self, plate: int = 0) -> np.ndarray:
        """w at plate ``plate``'s points per unit load amplitude (m/N, m/Pa or m/m)."""
        return self.w[plate] / self.load_amplitude

    # ---------------------------------------------------------------- reading the results
    @property
    def transfer_unit(self) -> str:
        """Unit of :meth:`transfer`: ``"m/N"``, ``"m/Pa"`` or ``"m/m"``."""
        return f"m/{self.load_unit}"

    def __repr__(self) -> str:
        """Summary: sweep, load, output points, wall time, and a few rows of the transfer
        function at the first output point (``|w / amplitude|`` to 4 significant digits,
        phase in degrees to 0.1 degree; all rows up to 6 frequencies, else the first 3 and
        the last 2)."""
        f = np.asarray(self.frequency_hz, dtype=float)
        npts = [int(np.shape(wi)[1]) for wi in self.w]
        amp = complex(self.load_amplitude)
        amp_s = f"{amp.real:.6g}" if amp.imag == 0 else f"{amp:.6g}"
        fields = "fields kept" if self.displacement is not None else "no fields"
        head = (f"HarmonicResponse: {f.size} frequenc{'ies' if f.size != 1 else 'y'}, "
                f"{f.min():.6g} - {f.max():.6g} Hz, "
                f"load in {self.load_unit} (amplitude {amp_s}), {self.seconds:.3g} s\n"
                f"  output points: {npts} per plate, {int(np.shape(self.p)[1])} pressure; "
                f"{fields}")
        plate = next((i for i, n in enumerate(npts) if n), None)
        if plate is None:
            return head
        h = self.transfer(plate)[:, 0]
        idx = list(range(f.size)) if f.size <= 6 else [0, 1, 2, None, f.size - 2, f.size - 1]
        rows = [("...", "", "") if i is None else (f[i], abs(h[i]), np.degrees(np.angle(h[i])))
                for i in idx]
        table = format_table(
            ["f (Hz)", f"|w{plate}_p0| ({self.transfer_unit})", "phase (deg)"], rows,
            [".6g", ".3e", ".1f"])
        return f"{head}\n  transfer at plate {plate}, point 0:\n{table}"

    def _columns(self) -> dict[str, np.ndarray]:
        cols: dict[str, np.ndarray] = {"frequency_hz": np.asarray(self.frequency_hz, float)}
        if self.error_estimate is not None:
            cols["error_estimate"] = np.asarray(self.error_estimate, dtype=float)
        for i, wi in enumerate(self.w):
            for k in range(np.shape(wi)[1]):
                cols.update(complex_columns(f"w{i}_p{k}", np.asarray(wi)[:, k], "m"))
        for k in range(np.shape(self.p)[1]):
            cols.update(complex_columns(f"pressure_p{k}", np.asarray(self.p)[:, k], "pa"))
        for name, F in (self.hold_down_forces or {}).items():
            for k in range(np.shape(F)[1]):
                cols.update(complex_columns(f"force_{name.replace(' ', '')}_p{k}",
                                            np.asarray(F)[:, k], "n"))
        return cols

    def to_dict(self) -> dict:
        """The sweep as plain, JSON-ready Python objects, without the displacement and
        pressure fields (``displacement``, ``pressure``: write those with
        :func:`~skfem_narrowgap.io.export.write_response`).

        Returns
        -------
        dict
            ``frequency_hz`` (list, Hz); ``load_unit``; ``load_amplitude_re`` and
            ``load_amplitude_im`` (N, Pa or m); ``transfer_unit`` (``"m/N"``, ...); ``seconds``;
            ``n_plate_points`` (list, per plate); ``n_pressure_points``; ``fields_kept`` (bool);
            ``method``, ``factorizations``, ``error_estimate`` and ``roundoff`` (lists per
            frequency, or None); ``w_re_m`` and ``w_im_m``: per plate a list over the frequencies of
            lists over the points (m, ``exp(i omega t)``); ``pressure_re_pa`` and
            ``pressure_im_pa``: a list over the frequencies of lists over the pressure points (Pa).
            Complex values are always split into ``_re`` / ``_im`` keys of the same nesting;
            non-finite numbers are None, so ``json.dumps(d, allow_nan=False)`` works. The transfer
            function is ``(w_re + i w_im) / load_amplitude``.

        Examples
        --------
        >>> from skfem_narrowgap import HarmonicResponse
        >>> h = HarmonicResponse(np.array([10.0, 20.0]), None, None,
        ...                      [np.array([[1e-3j], [np.nan]])], np.zeros((2, 0)), "N")
        >>> d = h.to_dict()
        >>> d["w_re_m"], d["w_im_m"]
        ([[[0.0], [None]]], [[[0.001], [0.0]]])
        >>> print(h)
        HarmonicResponse: 2 frequencies, 10 - 20 Hz, load in N (amplitude 1), 0 s
          output points: [1] per plate, 0 pressure; no fields
          transfer at plate 0, point 0:
          f (Hz)  |w0_p0| (m/N)  phase (deg)
              10      1.000e-03         90.0
              20            nan          nan
        """
        amp = complex(self.load_amplitude)
        w = [np.asarray(wi, dtype=complex) for wi in self.w]
        p = np.asarray(self.p, dtype=complex)
        return jsonable({
            "frequency_hz": np.asarray(self.frequency_hz, dtype=float),
            "load_unit": self.load_unit,
            "load_amplitude_re": amp.real, "load_amplitude_im": amp.imag,
            "transfer_unit": self.transfer_unit,
            "seconds": float(self.seconds),
            "n_plate_points": [int(wi.shape[1]) for wi in w],
            "n_pressure_points": int(p.shape[1]),
            "fields_kept": self.displacement is not None,
            "method": self.method, "factorizations": int(self.factorizations),
            "error_estimate": (None if self.error_estimate is None
                               else np.asarray(self.error_estimate, dtype=float)),
            "roundoff": (None if self.roundoff is None
                         else np.asarray(self.roundoff, dtype=float)),
            "w_re_m": [wi.real for wi in w], "w_im_m": [wi.imag for wi in w],
            "pressure_re_pa": p.real, "pressure_im_pa": p.imag,
            **({} if self.hold_down_forces is None else {
                "hold_down_forces_re_n": {k: np.real(v) for k, v in
                                          self.hold_down_forces.items()},
                "hold_down_forces_im_n": {k: np.imag(v) for k, v in
                                          self.hold_down_forces.items()}}),
        })

    def to_csv(self, path: str | PathLike) -> Path:
        """Write one row per frequency to the CSV file ``path``; returns its Path.

        Columns: ``frequency_hz`` (Hz); for plate ``i`` and its output point ``k``
        (``plate_points`` order) ``w<i>_p<k>_re_m`` and ``w<i>_p<k>_im_m``, the displacement
        w in m (absolute, ``exp(i omega t)``; divide by ``load_amplitude`` for the transfer
        function); for gap pressure point ``k`` ``pressure_p<k>_re_pa`` and
        ``pressure_p<k>_im_pa`` (Pa). The fields are not written. NaN is written ``nan``
        (:func:`~skfem_narrowgap.tables.write_csv`); read back with
        ``numpy.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)``.
        """
        return write_csv(path, self._columns())

    def plot(self, plate: int = 0, points: Sequence[int] | None = None, ax=None):
        """Magnitude (log scale) and phase (degrees) of the transfer functions vs frequency.

        Needs matplotlib (``pip install "skfem-narrowgap[figures]"``).

        Parameters
        ----------
        plate : int
            The plate whose output points are drawn.
        points : sequence of int, optional
            Positions among that plate's ``plate_points``; default all.
        ax : pair of matplotlib Axes, optional
            ``(magnitude_axes, phase_axes)`` to draw into; default a new figure with two
            axes, one above the other, sharing the frequency axis.

        Returns
        -------
        matplotlib.figure.Figure
            The figure: ``|w / amplitude|`` in m/N, m/Pa or m/m (one line per point,
            labelled ``point k``) above the phase ``angle(w / amplitude)`` in degrees, in
            (-180, 180], against the frequency in Hz.
        """
        try:
            import matplotlib.pyplot as plt
        except ImportError as exc:
            raise ImportError('HarmonicResponse.plot needs matplotlib: pip install '
                              '"skfem-narrowgap[figures]"') from exc
        if isinstance(plate, bool) or not isinstance(plate, int | np.integer) \
                or not 0 <= plate < len(self.w):
            raise ValueError(f"plate must be an index in [0, {len(self.w) - 1}], got {plate!r}")
        h = self.transfer(plate)
        if h.shape[1] == 0:
            raise ValueError(f"plate {plate} has no output points (plate_points)")
        pts = list(range(h.shape[1])) if points is None else [int(k) for k in points]
        if not pts or min(pts) < 0 or max(pts) >= h.shape[1]:
            raise ValueError(f"points must be positions in [0, {h.shape[1] - 1}], got "
                             f"{points!r}")
        if ax is None:
            fig, (ax_mag, ax_ph) = plt.subplots(2, 1, sharex=True, constrained_layout=True)
        else:
            ax_mag, ax_ph = ax
            fig = ax_mag.figure
        f = np.asarray(self.frequency_hz, dtype=float)
        for k in pts:
            ax_mag.plot(f, np.abs(h[:, k]), label=f"point {k}")
            ax_ph.plot(f, np.degrees(np.angle(h[:, k])), label=f"point {k}")
        ax_mag.set_yscale("log")
        ax_mag.set_ylabel(f"|w{plate}| / load ({self.transfer_unit})")
        ax_ph.set_ylabel("phase (deg)")
        ax_ph.set_xlabel("frequency (Hz)")
        ax_mag.legend()
        return fig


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
