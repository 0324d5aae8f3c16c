"""The six dimensionless parameters of the narrow gap model (eq. 4) and its validity range.

Plain functions of scalars: no meshes here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import check_positive, warn_validity
from .gas import PAPER_AIR, Gas

__all__ = ["DimensionlessParameters", "dimensionless_parameters", "check_validity"]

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
        Knudsen number (mean free path / h_0); not in eq. (4), but the no-slip walls of
        eq. (6) need it small.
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

    Returns
    -------
    list of str
        One message per violated limit (empty when the model applies).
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
    if par.knudsen > knudsen_max:
        messages.append(
            f"Knudsen number = mean free path / h0 = {par.knudsen:.3g} exceeds "
            f"{knudsen_max:g} (h0 = {h0:.4g} m, p0 = {gas.mean_pressure:.4g} Pa): "
            "rarefaction (wall slip) is not modelled"
        )
    if warn:
        for m in messages:
            warn_validity(m)
    return messages
