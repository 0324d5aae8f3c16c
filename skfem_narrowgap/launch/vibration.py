r"""Base random vibration of a coupled panel: the transfer functions per unit base acceleration
from its harmonic response, and their random response under an ASD table.

The panel's :class:`~skfem_narrowgap.coupled.loads.BaseMotion` (the base, i.e. the wall,
supports and spring anchors, moving by a displacement u) gives absolute displacements
:math:`w` per m of base motion. A base acceleration :math:`a = -\omega^2 u`, so per unit base
acceleration (m per m/s^2)

.. math::

    H_w = \frac{w}{-\omega^2}, \qquad H_{base} = \frac{1}{-\omega^2},

and the absolute acceleration :math:`-\omega^2 H_w = w` is the transmissibility. The
displacement relative to the wall (a gap between a plate and the wall) is :math:`H_w -
H_{base}`, between two plates at the same (x, y) :math:`H_{w,i} - H_{w,j}`; a spring to the
base (a hold-down) of stiffness k carries :math:`k (H_w - H_{base})` (N per m/s^2). The gap
pressure is :math:`p / (-\omega^2)` (Pa per m/s^2).
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Mapping

import numpy as np

from .._checks import ModelValidityWarning
from ..coupled.loads import BaseMotion
from ..coupled.response import sweep_validity_warnings
from ..fe.meshes.location import as_points
from ..solvers.progress import ProgressLike
from ..solvers.reduced_model import ReducedModel
from ..solvers.threads import solver_threads
from .random_result import RandomResponse
from .sampling import UnboundedResponseError
from .spectra import AccelerationSpectrum
from .spectral_response import _check_band, random_response

#: ``rom_tol`` of :func:`random_vibration` per unit of its ``tol``.
DEFAULT_ROM_TOL_FACTOR = 1e-3
#: Octaves of the band each reduced basis serves (ReducedModel(octaves=...)): a launch
#: spectrum's 20-2000 Hz holds many resonances, and on one basis every frequency paid for
#: all of them; on narrow bands each band pays its own first points. The stowed wing 12 x 12,
#: GEVS to 1 %, in one run: 95 LU units on two-octave bands, 106 on octaves, 123 on half
#: octaves (an earlier version, to 0.1 %: 16.2 s of processor time on one basis, 9.4 s on
#: octaves, 8.9 s on two octaves).
ROM_BAND_OCTAVES = 2.0

__all__ = ["plate_point_sets", "base_transfer", "default_gaps", "default_gap_widths",
           "random_vibration", "panel_random_response"]


def plate_point_sets(system, points) -> list[np.ndarray | None]:
    """One (2, k) array (or None) per plate: ``points`` for every plate, or one set each."""
    n = len(system.plates)
    per_plate = (isinstance(points, list | tuple) and len(points) == n and n > 1
                 and all(p is None or not isinstance(p, tuple) for p in points))
    sets = list(points) if per_plate else [points] * n
    return [None if p is None else as_points(f"points[{i}]" if per_plate else "points", p)
            for i, p in enumerate(sets)]


def default_gaps(system) -> dict[str, tuple[str, str]]:
    """The panel's gaps as relative displacements ``{"gap j": (above, below)}``, the opening
    ``w_above - w_below`` from ``panel.gap_plates`` (``"base"`` where the wall bounds a gap):
    one plate over the wall ``{"gap 0": ("w 0", "base")}``, two stacked plates ``{"gap 0":
    ("w 0", "w 1")}``, a stack on a wall ``{"gap 0": ("w 0", "base"), "gap 1": ("w 1",
    "w 0"), ...}``."""
    out = {}
    for j, touching in enumerate(system.gap_plates):
        above = [i for i, s in touching if s > 0]
        below = [i for i, s in touching if s < 0]
        out[f"gap {j}"] = (f"w {above[0]}" if above else "base",
                           f"w {below[0]}" if below else "base")
    return out


def default_gap_widths(system, gaps: Mapping[str, tuple[str, str]]) -> dict[str, float]:
    """The uniform width h0 (m) of each default gap ``"gap j"`` of ``gaps`` (none for a gap
    whose width varies)."""
    widths = {}
    for name in gaps:
        j = int(name.split()[1]) if name.startswith("gap ") else -1
        h0 = system.gaps[j].h0 if 0 <= j < len(system.gaps) else None
        if isinstance(h0, float | int) and not isinstance(h0, bool):
            widths[name] = float(h0)
    return widths


def base_transfer(system, plate_points, pressure_points=None, *, springs: bool = True,
                  method: str = "auto", rom_tol: float = 1e-8):
    """The transfer callable of ``system`` per unit base acceleration (module docstring).

    Parameters
    ----------
    system : CoupledSystem
        A coupled system: a :class:`~skfem_narrowgap.coupled.panel.CoupledPanel` or a
        :class:`~skfem_narrowgap.coupled.stack.PanelStack`.
        The base motion drives the wall, supports and springs.
    plate_points : list of (2, k) arrays or None
        Per plate, the points (m) where w is wanted, or None.
    pressure_points : array_like, optional
        Points in the gap (m) for the pressure.
    springs : bool
        Also return the force in every spring to the base (``"F springs i"``, N per m/s^2).
    method, rom_tol
        ``method`` and ``tol`` of :meth:`CoupledPanel.harmonic_response`.

    Returns
    -------
    callable
        ``transfer(frequency_hz) -> dict`` of complex arrays (n_f, k): ``"w i"`` (m per
        m/s^2, absolute), ``"base"`` (at plate 0's points), ``"p"`` (Pa per m/s^2),
        ``"F springs i"`` (plate springs to the base), ``"F hold-down <name>"`` (a
        :class:`~skfem_narrowgap.coupled.stack.PanelStack`'s hold-downs: the reaction on
        plate i, ``"plate i"``, or the spring force of an interface, ``"base-0"``, ``"0-1"``,
        N per m/s^2); and ``units``, the unit of each output.
    """
    spring = []
    probe_sets = []
    for i, pl in enumerate(system.plates):
        pts = plate_points[i]
        xy, stiff = pl.base_springs() if springs else (np.zeros((2, 0)), np.zeros(0))
        spring.append((0 if pts is None else pts.shape[1], stiff))
        both = xy if pts is None else np.hstack([pts, xy])
        probe_sets.append(both if both.shape[1] else None)
    held = system.hold_downs is not None
    loss = system.loss_factor  # a stack's springs carry (1 + i eta) k
    units = {f"w {i}": "m" for i, p in enumerate(plate_points) if p is not None}
    first = next((p for p in plate_points if p is not None), None)
    if first is not None:
        units["base"] = "m"
    if pressure_points is not None:
        units["p"] = "Pa"
    units.update({f"F springs {i}": "N" for i, (_, s) in enumerate(spring) if s.size})
    if held:  # a stack's hold-downs (PanelStack): their names from the panel
        units.update({f"F hold-down {n}": "N" for n in system.hold_down_outputs()[0]})

    # kept for every batch of frequencies; no round-off estimate (a random response does
    # not report it)
    reduced = ReducedModel(octaves=ROM_BAND_OCTAVES, roundoff=False)

    def transfer(frequency_hz: np.ndarray) -> dict[str, np.ndarray]:
        f = np.asarray(frequency_hz, dtype=float)
        extra = {"hold_down_forces": True} if held else {}
        r = system.harmonic_response(f, BaseMotion(1.0), plate_points=probe_sets,
                                    pressure_points=pressure_points, fields=False,
                                    method=method, tol=rom_tol, reduced_model=reduced,
                                    **extra)
        per_accel = -1.0 / (2 * np.pi * f) ** 2
        out = {}
        for i, (n_pts, stiff) in enumerate(spring):
            w = r.w[i] * per_accel[:, None]
            if plate_points[i] is not None:
                out[f"w {i}"] = w[:, :n_pts]
            if stiff.size:
                out[f"F springs {i}"] = stiff * complex(1.0, loss) * (w[:, n_pts:]
                                                                      - per_accel[:, None])
        if first is not None:
            out["base"] = np.repeat(per_accel[:, None], first.shape[1], axis=1)
        if pressure_points is not None:
            out["p"] = r.p * per_accel[:, None]
        for name, force in (r.hold_down_forces or {}).items():
            out[f"F hold-down {name}"] = force * per_accel[:, None]
        return out

    transfer.units = units
    return transfer


def random_vibration(system, asd: AccelerationSpectrum, *, points, pressure_points=None,
                     gaps: Mapping[str, tuple[str, str]] | None = None,
                     gap_widths: Mapping[str, float] | None = None,
                     velocity: bool = False, acceleration: bool = False,
                     springs: bool = True, band: tuple[float, float] | None = None,
                     tol: float = 1e-3, points_per_decade: int = 24,
                     max_samples: int = 20000, method: str = "auto",
                     rom_tol: float | None = None,
                     progress: ProgressLike = None) -> RandomResponse:
    """The random response of ``system`` to the base acceleration spectrum ``asd``.

    Parameters
    ----------
    system : CoupledSystem
        A coupled system: a :class:`~skfem_narrowgap.coupled.panel.CoupledPanel` or a
        :class:`~skfem_narrowgap.coupled.stack.PanelStack`.
        Its base motion moves wall, supports and springs together.
    asd : AccelerationSpectrum
        The base acceleration spectral density (g^2/Hz table).
    points : array_like or sequence
        Points (m) where the plates' displacement is reported: one set (array (2, k) or list
        of tuples) for every plate, or for several plates one set (or None) per plate.
    pressure_points : array_like, optional
        Points in the gap (m) for the gap pressure PSD and RMS.
    gaps : dict, optional
        ``{name: (a, b)}``: relative displacements ``a - b`` of outputs ``"w i"`` or
        ``"base"`` reported as gap closures; default :func:`default_gaps` (every gap of
        the panel, where both sides have points).
    gap_widths : dict, optional
        ``{name: width in m}``; default each default gap's uniform ``h0``.
    velocity, acceleration : bool
        Also report the plates' absolute velocity (m/s) and acceleration (m/s^2).
    springs : bool
        Report the forces in the plates' springs to the base (hold-downs on springs).
    band : (float, float), optional
        Integrate over this part of the spectrum only (Hz).
    tol, points_per_decade, max_samples, progress
        Of the adaptive sampling (:func:`~skfem_narrowgap.launch.sampling.integrate_adaptive`):
        every RMS to the relative error ``tol``.
    method, rom_tol
        ``method`` and ``tol`` of the harmonic response per batch of frequencies; a gap
        closure below ``10 rom_tol`` of the plates' motion counts as zero
        (``relative_floor`` of :func:`~skfem_narrowgap.launch.spectral_response.random_response`).
        Default ``rom_tol``: ``tol / 1000`` (1e-6 for the default ``tol``): a closure of 1 %
        of the plates' motion is then still accurate to ``tol / 10``. Much smaller values
        cost direct solves: near lightly damped resonances the reduced model's estimate
        has a round-off floor of about 1e-8.

    Returns
    -------
    RandomResponse
        Quantities ``"w i"`` (m), ``"w i velocity"``, ``"w i acceleration"``, the gaps
        (``"gap 0"``: m, with the 3-sigma closure against the width), ``"p"`` (Pa),
        ``"F springs i"`` and ``"F hold-down <name>"`` (N).
    """
    with solver_threads():
        if not isinstance(asd, AccelerationSpectrum):
            raise TypeError(f"asd must be an AccelerationSpectrum, got {type(asd).__name__}")
        rom_tol, floor = reduced_tolerances(tol, rom_tol)
        sets = plate_point_sets(system, points)
        transfer = base_transfer(system, sets, pressure_points, springs=springs, method=method,
                                 rom_tol=rom_tol)
        return panel_random_response(system, transfer, asd, sets, gaps=gaps, gap_widths=gap_widths,
                                     velocity=velocity, acceleration=acceleration, band=band,
                                     tol=tol, relative_floor=floor,
                                     points_per_decade=points_per_decade,
                                     max_samples=max_samples, progress=progress)


def reduced_tolerances(tol: float, rom_tol: float | None) -> tuple[float, float]:
    """``rom_tol`` of a random response to the relative accuracy ``tol`` (default
    ``DEFAULT_ROM_TOL_FACTOR tol``) and the relative floor below which a gap closure counts
    as zero (``10 rom_tol`` of the plates' motion, in [1e-9, 1e-3])."""
    if rom_tol is None:
        rom_tol = DEFAULT_ROM_TOL_FACTOR * tol
    return rom_tol, min(1e-3, max(1e-9, 10 * rom_tol))


def _same_points(sets: list, a: str, b: str) -> bool | None:
    """Whether outputs ``a`` and ``b`` (``"w i"`` or ``"base"``) are at the same points
    (None when one is the base, which moves rigidly: the same everywhere)."""
    if "base" in (a, b):
        return None
    pa, pb = (sets[int(x.split()[1])] for x in (a, b))
    return pa.shape == pb.shape and bool(np.allclose(pa, pb, rtol=0, atol=1e-12))


def panel_random_response(system, transfer, spectrum, sets: list, *, gaps, gap_widths,
                          velocity: bool, acceleration: bool, **options) -> RandomResponse:
    """:func:`~skfem_narrowgap.launch.spectral_response.random_response` of a panel's
    ``transfer`` (with its ``units``) at the plates' point ``sets``: every output but
    ``"base"``, the plates' velocities and accelerations if asked for, and the gaps (default
    :func:`default_gaps` where both sides have points, and the same points, with their
    widths); ``options`` go to ``random_response``.

    Raises
    ------
    ValueError
        A gap of ``gaps`` relates two plates' displacements at different points (a gap
        closure is a difference at one (x, y)).
    UnboundedResponseError
        The response is unbounded at an undamped resonance in the band (the message says how
        to add damping).
    """
    units = transfer.units
    if gaps is None:
        gaps = {n: ab for n, ab in default_gaps(system).items()
                if all(x in units for x in ab) and _same_points(sets, *ab) is not False}
        if gap_widths is None:
            gap_widths = default_gap_widths(system, gaps)
    for name, (a, b) in dict(gaps).items():
        if a in units and b in units and _same_points(sets, a, b) is False:
            raise ValueError(f"gaps[{name!r}] = ({a!r}, {b!r}) relates displacements at "
                             f"different points ({sets[int(a.split()[1])].T.tolist()} and "
                             f"{sets[int(b.split()[1])].T.tolist()} m): give both plates "
                             "the same points")
    plates = [k for k in units if k.startswith("w ")]
    # the model's validity once per call, at the top of the band, at the user's line (the
    # caller of random_vibration or acoustic_response); not once per batch of frequencies
    sweep_validity_warnings(system, _check_band(spectrum, options.get("band"))[1],
                            stacklevel=3)
    try:
        return random_response(_without_validity_warnings(transfer), spectrum,
                               outputs=[k for k in units if k != "base"],
                               velocity=plates if velocity else (),
                               acceleration=plates if acceleration else (),
                               relative=dict(gaps), gap_widths=gap_widths, units=units,
                               **options)
    except UnboundedResponseError as exc:
        raise UnboundedResponseError(
            f"the response of the {type(system).__name__} is unbounded near f = "
            f"{exc.frequency_hz:.6g} Hz: an undamped resonance (loss_factor = "
            f"{system.loss_factor:g}{', no gap' if not system.gaps else ''}), whose RMS is "
            f"infinite. Add damping: a structural loss factor (PanelStack(..., "
            f"loss_factor=0.01), CoupledPanel(..., blocks=[LossFactor(0.01)])), a viscous gap "
            f"model "
            f"(model='viscothermal'), outer radiation (OuterRadiation), or leave that "
            f"frequency out with band=", exc.frequency_hz) from None


def _without_validity_warnings(transfer):
    """``transfer`` with the per-batch :class:`ModelValidityWarning` of its harmonic
    responses silenced (they are warned once per call; its ``units`` kept)."""

    @functools.wraps(transfer)
    def quiet(frequency_hz):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ModelValidityWarning)
            return transfer(frequency_hz)

    return quiet
