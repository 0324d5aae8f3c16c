r"""Acoustic loads on the outer face of a plate: a diffuse field and a normal-incidence plane
wave, without forming the load's cross-spectral matrix.

A diffuse field's pressure on the face has the PSD :math:`S_p(f)` (Pa^2/Hz, from the band
levels, :mod:`~skfem_narrowgap.launch.bands`) at every point and the cross-spectral density
:math:`S_p \sin(kr)/(kr)` between points a distance r apart, :math:`k = \omega / c_0`. That
kernel is the average over all directions d of the unit sphere of plane waves,

.. math::

    \frac{\sin kr}{kr} = \frac{1}{4\pi}\oint e^{-i k\,\mathbf d\cdot(\mathbf x - \mathbf x')}
    \,d\Omega \approx \sum_q w_q\, e^{-i \boldsymbol\kappa_q \cdot \mathbf x}\,
    \overline{e^{-i \boldsymbol\kappa_q \cdot \mathbf x'}},

with the in-plane wave vectors :math:`\boldsymbol\kappa_q = k \sin\theta_q (\cos\phi_q,
\sin\phi_q)`; the rule (:func:`diffuse_directions`) is Gauss-Legendre in :math:`\cos\theta`
on [0, 1] (the kernel is even in it) times the trapezoid rule in :math:`\phi`, with enough
points for the plate's largest :math:`kr` that the kernel is reproduced to round-off. The
field is thus a set of uncorrelated plane waves of PSD :math:`w_q S_p`: the response PSD of an
output y is :math:`S_p \sum_q w_q |y_q|^2`. The fully correlated case (normal incidence) is
the single wave :math:`\kappa = 0`, the limit of the diffuse field as :math:`k \to 0`.

The response of output y (a probe :math:`c`, :math:`y = c^T x`) to the load :math:`b_q` is
(reciprocity: the operator is complex symmetric, :math:`T^T = T`, and the adjoint solve is
then a solve with T itself; the transpose is used, so it holds for any operator)

.. math::

    y_q = c^T T^{-1} b_q = z^T b_q, \qquad T^T z = c, \qquad
    z^T b_q = -\sigma_j \int_{plate\ j} z(\mathbf x)\, e^{-i\boldsymbol\kappa_q\cdot\mathbf x}
    \,dA,

one sparse LU and one solve per output and frequency (the adjoint field z), then a sum over
the plate's quadrature points per direction. The outer-face sign is that of
:class:`~skfem_narrowgap.coupled.loads.OuterPressure`: a positive pressure pushes the plate
towards the gap, the load :math:`-\sigma_j \int p\,w\,dA`. The pressure given is the one
acting on the face (for a rigidly backed face in a reverberant field, the blocked pressure,
which doubles the incident one; the correlation is sin kr / kr either way).
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.sparse as sp

from .._checks import check_positive
from ..coupled.response import probe_outputs
from ..physics.gas import PAPER_AIR
from ..solvers.progress import Progress, ProgressLike
from ..solvers.reduced_model import ReducedModel
from ..solvers.rom import reduced_sweeps
from ..solvers.threads import solver_threads
from .plane_wave_sums import CellOffsets, plane_wave_sums
from .vibration import ROM_BAND_OCTAVES

__all__ = ["diffuse_directions", "face_quadrature", "plane_wave_responses", "AdjointFields",
           "acoustic_transfer", "joint_acceptance", "FIELDS", "AcousticResolutionWarning"]

class AcousticResolutionWarning(UserWarning):
    """The plate mesh's quadrature is too coarse for the acoustic wavelength."""


#: The acoustic fields: a diffuse field, a plane wave at normal incidence (fully correlated).
FIELDS = ("diffuse", "normal")
#: How :class:`AdjointFields` solves: one LU per frequency, or reduced models.
ADJOINT_METHODS = ("auto", "direct", "rom")
#: ``method="auto"`` takes the reduced models up to this many probes (one model each)
ROM_MAX_PROBES = 4
#: Bytes of the adjoint fields of a block of frequencies held at once (reduced model).
STATE_BYTES = 256 * 2**20


def diffuse_directions(kr_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Plane-wave directions whose average reproduces sin(kr)/(kr) for ``0 <= kr <= kr_max``.

    Returns
    -------
    s : ndarray, shape (2, m)
        In-plane components ``sin(theta) (cos(phi), sin(phi))`` of the unit directions;
        the wave vector is ``k s``.
    weights : ndarray, shape (m,)
        Positive, summing to 1.

    Notes
    -----
    ``n_phi = kr_max + 8 kr_max^(1/3) + 12`` trapezoid points in phi (their error is of the
    order of the Bessel function :math:`J_{n_\\phi}(kr)`, negligible once the order exceeds
    the argument by that margin), rounded up to an even number: the second half of the
    directions are the opposites of the first, in the same order. ``n_mu = kr_max / 2 + 2
    kr_max^(1/3) + 8`` Gauss points in ``cos(theta)`` on [0, 1], where the integrand
    :math:`J_0(kr\\sqrt{1-\\mu^2})` is an entire function of mu.
    """
    kr = float(kr_max)
    if not np.isfinite(kr) or kr < 0:
        raise ValueError(f"kr_max must be a finite number >= 0, got {kr_max!r}")
    n_phi = 2 * int(np.ceil((kr + 8 * kr ** (1 / 3) + 12) / 2))  # even: opposite pairs
    n_mu = int(np.ceil(kr / 2 + 2 * kr ** (1 / 3) + 8))
    x, w = np.polynomial.legendre.leggauss(n_mu)
    mu, wmu = 0.5 * (x + 1), 0.5 * w  # on [0, 1], weights summing to 1
    phi = 2 * np.pi * np.arange(n_phi // 2) / n_phi  # the other half: phi + pi
    sin_t = np.sqrt(1 - mu**2)
    s = np.stack([np.outer(sin_t, np.cos(phi)).ravel(), np.outer(sin_t, np.sin(phi)).ravel()])
    weights = np.repeat(wmu, n_phi // 2) / n_phi
    return np.hstack([s, -s]), np.concatenate([weights, weights])


def face_quadrature(plate) -> tuple[np.ndarray, np.ndarray]:
    """The quadrature points ``x`` (2, n_qp) and weights ``dx`` (n_qp,) (m, m^2) of a
    structure's face (:class:`~skfem_narrowgap.fe.face.Face`)."""
    return plate.face.points, plate.face.weights


def _at_quadrature(plate, U: np.ndarray) -> np.ndarray:
    """DOF vectors ``U`` (ndofs, K) of a structure: w at its face's quadrature points,
    (n_qp, K)."""
    return plate.face.at_quadrature(U)


def plane_wave_responses(system, frequency_hz: float, kappa: np.ndarray, probes, *,
                         plate: int = 0) -> np.ndarray:
    """Responses of the outputs ``probes`` to unit plane-wave pressures on the outer face of
    plate ``plate`` at one frequency, by reciprocity (module docstring).

    Parameters
    ----------
    system : CoupledSystem
        A coupled system: a :class:`~skfem_narrowgap.coupled.panel.CoupledPanel` or a
        :class:`~skfem_narrowgap.coupled.stack.PanelStack`.
    frequency_hz : float
        Frequency, Hz.
    kappa : ndarray, shape (2, m)
        In-plane wave vectors (rad/m): the pressure ``exp(-i kappa . x)`` Pa.
    probes : scipy.sparse matrix, shape (K, number of unknowns)
        Outputs as functionals of the panel's unknowns (``coupled.response.probe_outputs``).
    plate : int
        The plate whose outer face is loaded.

    Returns
    -------
    ndarray, shape (K, m)
        Output per Pa (m/Pa, Pa/Pa), ``exp(i omega t)``.
    """
    lu = system.factorize(2 * np.pi * float(frequency_hz))
    Z = lu.solve(np.asarray(probes.T.todense(), dtype=complex), trans="T")  # T^T z = c
    return _plane_waves_of_adjoint(system, Z, kappa, plate)


def _plane_waves_of_adjoint(system, Z: np.ndarray, kappa: np.ndarray, plate: int,
                            cells: CellOffsets | None = None) -> np.ndarray:
    """``z^T b_q`` (K, m) for the adjoint fields Z (n, K) of the probes (module docstring);
    ``cells``: the face's :class:`CellOffsets` (formed here if not given)."""
    plates, _ = system.split(Z)
    pl = system.plates[plate]
    x, dx = face_quadrature(pl)
    weighted = _at_quadrature(pl, np.asarray(plates[plate])) * dx[:, None]
    if cells is None:
        cells = CellOffsets(pl.face.cell_points)
    return -system.sides[plate] * plane_wave_sums(x, weighted, np.asarray(kappa, float), cells)


class AdjointFields:
    """The adjoint fields ``z`` (``T^T z = c``) of the probes C at batches of frequencies.

    ``method="direct"``: one sparse LU per frequency solves every probe's problem at once.
    ``"rom"``: a reduced model of each probe's problem, kept between batches
    (:func:`~skfem_narrowgap.solvers.rom.reduced_sweeps` with one
    :class:`~skfem_narrowgap.solvers.reduced_model.ReducedModel` per probe, on octave
    bands, the factorizations shared by the probes; the operator must be split and complex
    symmetric, ``T^T = T``), ``tol`` relative to each field. ``"auto"`` (default):
    ``"rom"`` for a split, symmetric operator and up to :data:`ROM_MAX_PROBES` probes,
    else ``"direct"``. ``exp(i omega t)``.
    """

    def __init__(self, system, C: sp.csr_matrix, *, method: str = "auto",
                 tol: float = 1e-6) -> None:
        if method not in ADJOINT_METHODS:
            raise ValueError(f"method must be one of {ADJOINT_METHODS}, got {method!r}")
        reducible = system.operator.is_split and system.operator.symmetric
        if method == "rom" and not reducible:
            raise ValueError("method='rom' needs a split, complex-symmetric operator (a "
                             "uniform gap); use method='direct'")
        if method == "auto":
            method = "rom" if reducible and C.shape[0] <= ROM_MAX_PROBES else "direct"
        self.system, self.method, self.tol = system, method, tol
        self.C = np.asarray(C.T.todense(), dtype=complex)  # (n, K)
        self.models = [ReducedModel(octaves=ROM_BAND_OCTAVES, roundoff=False)
                       for _ in range(self.C.shape[1])]

    def __call__(self, frequency_hz: np.ndarray):
        """``(f_i, Z_i)`` for every frequency (Hz) of the batch, Z_i (n, K), in order."""
        f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
        if self.method == "direct":
            for fi in f:
                lu = self.system.factorize(2 * np.pi * float(fi))
                yield fi, lu.solve(self.C, trans="T")
            return
        n, k = self.C.shape
        step = max(8, STATE_BYTES // (16 * n * k))
        for a in range(0, f.size, step):  # the states of a block of frequencies at a time
            om = 2 * np.pi * f[a: a + step]
            sweeps = reduced_sweeps(self.system.operator, om, list(self.C.T), tol=self.tol,
                                    reduced_models=self.models)  # the LUs shared by the probes
            X = np.stack([s.states for s in sweeps], axis=2)  # (n_f, n, K)
            yield from zip(f[a: a + step], X, strict=True)


def _diameter(x: np.ndarray) -> float:
    return float(np.hypot(*(x.max(axis=1) - x.min(axis=1))))


def _check_field_and_plate(system, field: str, plate) -> None:
    """Raise ValueError unless ``field`` is one of :data:`FIELDS` and ``plate`` indexes one of
    the panel's plates."""
    if field not in FIELDS:
        raise ValueError(f"field must be one of {FIELDS}, got {field!r}")
    if isinstance(plate, bool) or not isinstance(plate, int | np.integer) \
            or not 0 <= plate < len(system.plates):
        raise ValueError(f"plate must be an index in [0, {len(system.plates) - 1}], got "
                         f"{plate!r}")


def _outside_speed_of_sound(system, c0: float | None) -> float:
    """The outside air's speed of sound, m/s: ``c0``, or by default the (first) gap gas's, in
    vacuum :data:`~skfem_narrowgap.physics.gas.PAPER_AIR`'s."""
    if c0 is None:
        c0 = system.gaps[0].gas.speed_of_sound if system.gaps else PAPER_AIR.speed_of_sound
    return float(check_positive("c0", c0, "m/s"))


def _stacked_probes(system, plate_points, pressure_points):
    """The output names, their probes stacked into one CSR matrix (K, number of unknowns), and
    the row offsets of each name's block (len(names) + 1)."""
    probes, _ = probe_outputs(system, plate_points, pressure_points)
    names = list(probes)
    if not names:
        raise ValueError("give plate_points or pressure_points: there is nothing to report")
    C = sp.vstack([probes[n] for n in names]).tocsr()
    cuts = np.cumsum([0] + [probes[n].shape[0] for n in names])
    return names, C, cuts


def _resolved_frequency(dx_face: np.ndarray, c0: float) -> float:
    """The highest frequency (Hz) whose plane waves the face's quadrature resolves: two points
    per wavelength at the mean point spacing."""
    return c0 / (2 * np.sqrt(dx_face.sum() / dx_face.size))


def _output_units(names: list[str]) -> dict[str, str]:
    """The unit of each output: Pa for the pressure, m for the deflections and the base."""
    units = {n: "Pa" if n == "p" else "m" for n in names}
    if "w 0" in names:
        units["base"] = "m"  # the wall does not move: zero, for the gap closure of plate 0
    return units


def _under_resolution_message(f_max: float, f_resolved: float, plate: int, c0: float) -> str:
    """The text of the :class:`AcousticResolutionWarning` for loads up to ``f_max`` Hz."""
    return (f"acoustic loads up to {f_max:.4g} Hz: the quadrature of plate {plate}'s "
            f"face (spacing {c0 / (2 * f_resolved):.3g} m) resolves the acoustic "
            f"wavelength only up to {f_resolved:.4g} Hz (two points per wavelength); "
            "above it the diffuse-field loads are under-integrated: refine the plate mesh "
            "or limit the band")


def _weighted_responses(system, fi: float, Z: np.ndarray, plate: int, field: str, c0: float,
                        diameter: float, cells: CellOffsets) -> np.ndarray:
    """The probes' responses at frequency ``fi`` (Hz) from their adjoint fields Z (n, K),
    per plane wave of the field, each times the square root of its weight: (K, m)."""
    if field == "normal":
        s, w = np.zeros((2, 1)), np.ones(1)
    else:
        s, w = diffuse_directions(2 * np.pi * fi / c0 * diameter)
    y = _plane_waves_of_adjoint(system, Z, 2 * np.pi * fi / c0 * s, plate, cells)
    return y * np.sqrt(w)


def _padded_responses(rows: list[np.ndarray], n_outputs: int) -> np.ndarray:
    """The per-frequency responses (K, m_i) in one array (n_f, K, max m_i), zero-padded."""
    m = max(r.shape[1] for r in rows)
    Y = np.zeros((len(rows), n_outputs, m), dtype=complex)
    for i, r in enumerate(rows):
        Y[i, :, :r.shape[1]] = r
    return Y


def acoustic_transfer(system, plate_points, pressure_points=None, *, plate: int = 0,
                      field: str = "diffuse", c0: float | None = None,
                      method: str = "auto", rom_tol: float = 1e-6,
                      progress: ProgressLike = None):
    """The transfer callable of ``system`` per Pa of acoustic pressure on plate ``plate``'s
    outer face, for :func:`~skfem_narrowgap.launch.spectral_response.random_response`.

    Parameters
    ----------
    system : CoupledSystem
        A coupled system: a :class:`~skfem_narrowgap.coupled.panel.CoupledPanel` or a
        :class:`~skfem_narrowgap.coupled.stack.PanelStack`.
    plate_points : list of (2, k) arrays or None
        Per plate, the points (m) where w is wanted.
    pressure_points : array_like, optional
        Points in the gap (m) for the pressure.
    plate : int
        The plate whose outer face the sound reaches.
    field : {"diffuse", "normal"}
        A diffuse field (sin kr / kr) or a plane wave at normal incidence (fully
        correlated).
    c0 : float, optional
        Speed of sound of the outside air, m/s; default the (first) gap gas's, in vacuum
        :data:`~skfem_narrowgap.physics.gas.PAPER_AIR`'s.
    method, rom_tol
        How the probes' adjoint fields are found per batch of frequencies
        (:class:`AdjointFields`): ``"auto"`` (default: ``"rom"`` up to
        :data:`ROM_MAX_PROBES` probes on a split, symmetric operator, else ``"direct"``),
        ``"direct"`` (one LU per frequency) or ``"rom"`` (a reduced model per probe kept
        between batches); ``rom_tol`` the reduced model's relative tolerance, in
        (0, 1e-2].
    progress : None, True or callable
        After each frequency, ``progress(i, n, f_hz)``.

    Returns
    -------
    callable
        ``transfer(frequency_hz) -> dict``: ``"w i"`` (n_f, k, m) in m/Pa and ``"p"`` in
        Pa/Pa, the last axis over the plane waves (each times the square root of its
        weight); ``transfer.units`` the unit of each output.
    """
    with solver_threads():
        _check_field_and_plate(system, field, plate)
        c0 = _outside_speed_of_sound(system, c0)
        names, C, cuts = _stacked_probes(system, plate_points, pressure_points)
        x_face, dx_face = face_quadrature(system.plates[plate])
        diameter = _diameter(x_face)
        f_resolved = _resolved_frequency(dx_face, c0)
        units = _output_units(names)
        adjoint = AdjointFields(system, C, method=method, tol=rom_tol)
        cells = CellOffsets(system.plates[plate].face.cell_points)  # once, for every frequency

        def transfer(frequency_hz: np.ndarray) -> dict[str, np.ndarray]:
            f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
            if field == "diffuse" and f.max() > f_resolved:
                warnings.warn(_under_resolution_message(f.max(), f_resolved, plate, c0),
                              AcousticResolutionWarning, stacklevel=2)
            bar = Progress(progress, "acoustic transfer", total=f.size, unit="Hz")
            rows = []
            with solver_threads():  # the plane-wave sums too (called after the set-up)
                for i, (fi, Z) in enumerate(adjoint(f)):
                    rows.append(_weighted_responses(system, fi, Z, plate, field, c0,
                                                    diameter, cells))
                    bar(i + 1, f.size, float(fi))
            Y = _padded_responses(rows, C.shape[0])
            out = {n: Y[:, cuts[j]:cuts[j + 1]] for j, n in enumerate(names)}
            if "base" in units:
                out["base"] = np.zeros_like(out["w 0"])
            return out

        transfer.units = units
        return transfer


def joint_acceptance(plate, shape, frequency_hz, *, c0: float = 340.0) -> np.ndarray:
    r"""The joint acceptance of a mode shape in a diffuse field,

    .. math::

        j^2(k) = \frac{1}{A^2} \int\!\!\int \phi(\mathbf x)\,\phi(\mathbf x')\,
        \frac{\sin k|\mathbf x - \mathbf x'|}{k|\mathbf x - \mathbf x'|}\,dA\,dA',

    with the plate's area A: the generalized force PSD of the mode is :math:`S_p A^2 j^2`.

    Parameters
    ----------
    plate : Plate
        Gives the face and its quadrature.
    shape : callable or ndarray
        The mode shape: a real function ``phi(x, y)`` (m in, arrays) or a DOF vector.
    frequency_hz : array_like
        Frequencies, Hz (> 0).
    c0 : float
        Speed of sound, m/s.

    Returns
    -------
    ndarray
        j^2 per frequency (dimensionless).
    """
    f = np.atleast_1d(np.asarray(check_positive("frequency_hz", frequency_hz, "Hz"), float))
    check_positive("c0", c0, "m/s")
    x, dx = face_quadrature(plate)
    if callable(shape):
        phi = np.asarray(shape(x[0], x[1]), dtype=float)
    else:
        phi = _at_quadrature(plate, np.asarray(shape, dtype=float)[:, None])[:, 0]
    weighted = (phi * dx)[:, None]
    area, diameter = dx.sum(), _diameter(x)
    out = np.empty(f.size)
    cells = CellOffsets(plate.face.cell_points)
    for i, fi in enumerate(f):
        k = 2 * np.pi * fi / c0
        s, w = diffuse_directions(k * diameter)
        g = plane_wave_sums(x, weighted, k * s, cells)[0]
        out[i] = float(np.sum(w * np.abs(g) ** 2)) / area**2
    return out
