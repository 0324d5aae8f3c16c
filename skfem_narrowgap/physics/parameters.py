"""The six dimensionless parameters of the narrow gap model (eq. 4) and its validity range.

Plain functions of scalars: no meshes here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import check_positive, warn_validity
from .gas import PAPER_AIR, Gas, check_gas
from .rarefaction import Rarefaction, knudsen_limit, knudsen_message

__all__ = [
    "DimensionlessParameters",
    "dimensionless_parameters",
    "check_validity",
    "gap_validity_warnings",
]

#: Default upper limits used by :func:`check_validity`.
REDUCED_FREQUENCY_LIMIT = 0.1
NARROWNESS_LIMIT = 0.1
KNUDSEN_LIMIT = 0.01


@dataclass(frozen=True)
class DimensionlessParameters:
    """The parameters of eq. (4).

    Attributes
    ----------
    s : float
        Shear wave number h_0 sqrt(rho_0 omega / mu): gap width over viscous boundary layer.
    sigma : float
        Square root of the Prandtl number, sqrt(mu C_p / lambda).
    k : float
        Reduced frequency omega h_0 / c_0: gap width over acoustic wavelength (times 2 pi).
    gamma : float
        Ratio of specific heats C_p / C_v.
    g : float
        Narrowness of the gap h_0 / l_x.
    a : float
        Aspect ratio of the panel l_y / l_x.
    knudsen : float
        Knudsen number Kn = l / h_0, ``l`` = :meth:`Gas.mean_free_path`; not in eq. (4),
        but the no-slip walls of eq. (6) need it below 0.01 (else see
        :class:`~skfem_narrowgap.physics.rarefaction.Rarefaction`).
    """

    s: float
    sigma: float
    k: float
    gamma: float
    g: float
    a: float
    knudsen: float


def dimensionless_parameters(
    omega: float, h0: float, lx: float, ly: float | None = None, gas: Gas = PAPER_AIR
) -> DimensionlessParameters:
    """Evaluate the dimensionless parameters of eq. (4).

    Parameters
    ----------
    omega : float
        Angular frequency, rad/s (> 0).
    h0 : float
        Mean gap width, m (> 0).
    lx, ly : float
        Half-lengths of the panel, m (> 0); ``ly`` defaults to ``lx``. For a panel that is not
        rectangular use the smallest distance from the centre to an open edge as ``lx``.
    gas : Gas
        Gas in the gap; default the paper's air (eq. 21).

    Returns
    -------
    DimensionlessParameters
    """
    check_positive("omega", omega, "rad/s")
    check_positive("h0", h0, "m")
    check_positive("lx", lx, "m")
    check_gas(gas)
    ly = lx if ly is None else ly
    check_positive("ly", ly, "m")
    return DimensionlessParameters(
        s=float(h0 * np.sqrt(gas.density * omega / gas.viscosity)),
        sigma=gas.sigma,
        k=float(omega * h0 / gas.speed_of_sound),
        gamma=gas.gamma,
        g=float(h0 / lx),
        a=float(ly / lx),
        knudsen=float(gas.mean_free_path() / h0),
    )


def _validity_messages(omega, h0, lx, gas, k_max, g_max, knudsen_max,
                       frequency_text: str, rarefaction=None) -> list[str]:
    """Messages for the violated limits; ``omega`` (rad/s) and ``h0`` (m) may be arrays:
    the largest omega and h0 enter k and g, the smallest h0 the Knudsen number."""
    h_max, h_min = float(np.max(h0)), float(np.min(h0))
    messages = []
    if omega is not None:
        om = float(np.max(omega))
        k = om * h_max / gas.speed_of_sound
        if k > k_max:
            messages.append(
                f"reduced frequency k = omega h0 / c0 = {k:.3g} exceeds {k_max:g} "
                f"({frequency_text}, h0 = {h_max:.4g} m, c0 = {gas.speed_of_sound:.4g} m/s): "
                "the gap is not narrow compared with the acoustic wavelength"
                + ("; the pressure is not uniform across the gap, the model does not apply"
                   if k > 1 else "")
            )
    g = 0.0 if lx is None else h_max / lx
    if g > g_max:  # the wording of GapFE's own narrowness warning
        h_text = f"{h_max}" if np.ndim(h0) == 0 else f"max {h_max:.4g}"
        messages.append(
            f"narrowness g = h0 / l = {g:.3g} exceeds {g_max:g} (h0 = {h_text} m, panel "
            f"half-width l = {lx:.4g} m): the gap is not narrow and the model's edge effects "
            "are not small" + (". Is h0 in metres?" if g > 1 else "")
        )
    kn = gas.mean_free_path() / h_min
    limit, _ = knudsen_limit(knudsen_max, rarefaction)
    if kn > limit:
        messages.append(knudsen_message(
            kn, rarefaction, f" (h0 = {h_min:.4g} m, mean free path = "
            f"{gas.mean_free_path():.3g} m at p0 = {gas.mean_pressure:.4g} Pa)", knudsen_max))
    return messages


def check_validity(
    omega: float,
    h0: float,
    lx: float,
    gas: Gas = PAPER_AIR,
    *,
    k_max: float = REDUCED_FREQUENCY_LIMIT,
    g_max: float = NARROWNESS_LIMIT,
    knudsen_max: float = KNUDSEN_LIMIT,
    warn: bool = True,
    rarefaction: Rarefaction | str | None = None,
) -> list[str]:
    """Check that the narrow gap model applies; warn naming each number that is too large.

    The model (eqs. 5-7) neglects terms of relative order k^2 (pressure constant across the
    gap) and g (edge effects over a length of order h_0 at the open edges), and assumes no
    slip at the walls (Knudsen number small).

    Parameters
    ----------
    omega : float
        Angular frequency, rad/s.
    h0 : float
        Mean gap width, m.
    lx : float
        Smallest in-plane half-length of the panel, m.
    gas : Gas
        Gas in the gap.
    k_max, g_max, knudsen_max : float
        Limits for the reduced frequency, the narrowness and the Knudsen number
        (defaults 0.1, 0.1, 0.01).
    warn : bool
        Emit a :class:`~skfem_narrowgap._checks.ModelValidityWarning` per violated limit.
    rarefaction : None, str or Rarefaction
        The rarefaction model in use: ``None`` checks Kn against ``knudsen_max`` and names
        the option to use; ``"slip"`` against 0.1, ``"transition"`` against 10.

    Returns
    -------
    list of str
        One message per violated limit (empty when the model applies).

    See Also
    --------
    gap_validity_warnings : the same checks for a frequency in Hz (or none), for arrays of gap
        widths and frequencies, with a ``stacklevel`` for callers inside the package.
    """
    par = dimensionless_parameters(omega, h0, lx, lx, gas)
    messages = []
    if par.k > k_max:
        messages.append(
            f"reduced frequency k = omega h0 / c0 = {par.k:.3g} exceeds {k_max:g} "
            f"(omega = {omega:.4g} rad/s, h0 = {h0:.4g} m): the gap is not narrow compared "
            "with the acoustic wavelength"
        )
    if par.g > g_max:
        messages.append(
            f"narrowness g = h0 / lx = {par.g:.3g} exceeds {g_max:g} "
            f"(h0 = {h0:.4g} m, lx = {lx:.4g} m): edge effects of order g are neglected"
        )
    limit, _ = knudsen_limit(knudsen_max, rarefaction)
    if par.knudsen > limit:
        messages.append(knudsen_message(
            par.knudsen, rarefaction, f" (h0 = {h0:.4g} m, p0 = {gas.mean_pressure:.4g} Pa)",
            knudsen_max))
    if warn:
        for m in messages:
            warn_validity(m)
    return messages


def gap_validity_warnings(
    h0,
    half_width: float | None,
    gas: Gas = PAPER_AIR,
    frequency_hz=None,
    *,
    stacklevel: int = 1,
    k_max: float = REDUCED_FREQUENCY_LIMIT,
    g_max: float = NARROWNESS_LIMIT,
    knudsen_max: float = KNUDSEN_LIMIT,
    rarefaction: Rarefaction | str | None = None,
) -> list[str]:
    """Warn (:class:`~skfem_narrowgap._checks.ModelValidityWarning`) for each dimensionless
    number of a gap outside the range of the narrow gap model, naming the number.

    Checks the narrowness ``g = h0 / l``, ``l = half_width`` (<= ``g_max``) and the Knudsen number
    ``mean free path / h0`` (<= ``knudsen_max``), and, when a frequency is given, the reduced
    frequency ``k = 2 pi f h0 / c0`` (<= ``k_max``). For the finite element gap and the
    harmonic response: call it once per gap (frequency ``None``) and once per sweep (the
    frequencies).

    Parameters
    ----------
    h0 : float or array_like
        Gap width(s), m, > 0. For a variable gap give its values (e.g. at the nodes): the
        largest enters g and k, the smallest the Knudsen number.
    half_width : float or None
        In-plane half-width of the panel, m, > 0: the smallest distance from the centre to an
        open edge (for a rectangle, the smaller half-length). ``None``: the narrowness is not
        checked (a function of the gap alone, such as
        :func:`~skfem_narrowgap.physics.narrow_gap.gap_coefficients`).
    gas : Gas
        Gas in the gap (mean free path, speed of sound); default the paper's air.
    frequency_hz : float or array_like, optional
        Frequency or frequencies, Hz, real and > 0; the largest is checked. ``None``: the
        reduced frequency is not checked.
    stacklevel : int
        Where the warning points, counted from the caller of this function: 1 (default) is
        the line calling it, 2 that line's caller (use 2 from inside a constructor or a
        solver method so that the warning names the user's line), ...
    k_max, g_max, knudsen_max : float
        Limits (defaults 0.1, 0.1, 0.01, as :func:`check_validity`).
    rarefaction : None, str or Rarefaction
        The rarefaction model in use (the Knudsen limit, as :func:`check_validity`).

    Returns
    -------
    list of str
        The messages warned, one per violated limit (empty when the model applies).

    Raises
    ------
    TypeError
        A number is given as a string or bool, or ``gas`` is not a :class:`Gas`.
    ValueError
        ``h0``, ``half_width`` or a frequency is not finite and > 0.

    Examples
    --------
    >>> import warnings
    >>> from skfem_narrowgap.physics.parameters import gap_validity_warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     msgs = gap_validity_warnings(1e-9, 0.49)
    >>> msgs[0].split(" = ")[0]
    'Knudsen number'
    """
    check_gas(gas)
    check_positive("h0", h0, "m")
    if half_width is not None:
        check_positive("half_width", half_width, "m")
    if isinstance(stacklevel, bool) or not isinstance(stacklevel, int) or stacklevel < 1:
        raise ValueError(f"stacklevel must be an integer >= 1, got {stacklevel!r}")
    omega, text = None, ""
    if frequency_hz is not None:
        check_positive("frequency_hz", frequency_hz, "Hz")
        omega = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
        text = f"f = {float(np.max(frequency_hz)):.4g} Hz"
    messages = _validity_messages(omega, np.asarray(h0, dtype=float),
                                  None if half_width is None else float(half_width), gas,
                                  k_max, g_max, knudsen_max, text, rarefaction)
    for m in messages:
        warn_validity(m, stacklevel=stacklevel + 2)
    return messages
