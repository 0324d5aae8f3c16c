"""A channel through a plate (physics/channels.py): the tube's B against Womersley's Bessel form
and a numerical solution of the radial problem, the Poiseuille and boundary-layer limits of
the round and slot impedances, the compliance's isothermal and adiabatic limits, the transfer
matrix (lumped limit, reciprocity, cascading), slip, end corrections, bad inputs and the
validity warnings.

References computed here, not by the code under test: scipy.special.jv in Womersley's
i^(3/2) form, scipy.integrate.solve_bvp of the radial ODE, closed-form limits written out,
scipy.integrate.dblquad of Rayleigh's piston integral.
"""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest
from scipy.integrate import dblquad, solve_bvp
from scipy.special import jv

from skfem_narrowgap._checks import ModelValidityWarning
from skfem_narrowgap.physics import (
    PAPER_AIR,
    Channel,
    air,
    channel_admittance,
    channel_impedance,
    channel_line_constants,
    channel_transfer_matrix,
    end_correction,
    tube_B,
    tube_polytropic_constant,
)
from skfem_narrowgap.physics.narrow_gap import B
from skfem_narrowgap.physics.slip import slip_B

GAS = PAPER_AIR
MU, RHO = GAS.viscosity, GAS.density


def _omega(s: float, d: float) -> float:
    """Angular frequency giving the shear wave number s on the length d."""
    return s**2 * MU / (RHO * d**2)


def _womersley(s):
    """Womersley's mean velocity factor, ``1 - 2 J1(i^(3/2) s) / (i^(3/2) s J0(i^(3/2) s))``."""
    z = np.exp(3j * np.pi / 4) * np.asarray(s, dtype=float)
    return 1.0 - 2.0 * jv(1, z) / (z * jv(0, z))


def _bvp_mean(s: float, slip: float = 0.0) -> complex:
    """Cross-section mean of u(r), u'' + u'/r = i s^2 (u - 1) on (0, 1), u'(0) = 0,
    u(1) = -slip u'(1) (Maxwell slip, length slip * a), by solve_bvp (singular term S/r),
    real and imaginary parts apart; the mean 2 int u r dr carried as a state."""
    s2 = s * s

    def f(r, y):
        ur, dur, ui, dui, mr, mi = y
        return np.vstack([dur, -s2 * ui, dui, s2 * (ur - 1.0), 2 * r * ur, 2 * r * ui])

    def bc(y0, y1):
        return np.array([y0[1], y0[3], y1[0] + slip * y1[1], y1[2] + slip * y1[3],
                         y0[4], y0[5]])

    sing = np.zeros((6, 6))
    sing[1, 1] = sing[3, 3] = -1.0
    r = np.linspace(0.0, 1.0, 801)
    sol = solve_bvp(f, bc, r, np.zeros((6, r.size)), S=sing, tol=1e-9, max_nodes=50_000)
    assert sol.success
    return complex(sol.y[4, -1], sol.y[5, -1])


# ---------------------------------------------------------------- the tube's B
@pytest.mark.parametrize("s", [0.3, 1.0, 1.99, 2.01, 3.0, 7.0, 30.0, 300.0])
def test_tube_B_is_womersleys_bessel_form(s):
    ref = _womersley(s)
    assert abs(tube_B(s) - ref) <= 1e-13 * abs(ref)


@pytest.mark.parametrize("s", [0.5, 2.0, 5.0, 12.0])
def test_tube_B_solves_the_radial_problem(s):
    """The second method: the momentum equation across the tube solved numerically."""
    assert abs(tube_B(s) - _bvp_mean(s)) < 2e-7


def test_tube_B_limits_and_series_without_cancellation():
    s = np.array([1e-6, 1e-3, 1e-2])
    b = tube_B(s)
    q = 1j * s**2 / 4
    np.testing.assert_allclose(b, q / 2 - q**2 / 3 + 11 * q**3 / 48, rtol=1e-13)
    big = np.array([1e3, 1e6, 1e12])
    beta = big * np.exp(1j * np.pi / 4)
    np.testing.assert_allclose(tube_B(big), 1 - 2 / beta + 1 / beta**2 + 1 / (4 * beta**3),
                               rtol=1e-12)  # the next term, 1e-12 at s = 1e3
    assert tube_B(0.0) == 0.0
    # even in beta: a complex s and its negative give the same, Im B > 0 for real s
    assert tube_B(1.5 + 0.3j) == pytest.approx(tube_B(-1.5 - 0.3j), rel=1e-14)
    assert np.all(tube_B(np.linspace(0.1, 100, 50)).imag > 0)


def test_tube_polytropic_constant_limits():
    n = tube_polytropic_constant([1e-5, 1e5], GAS.sigma, GAS.gamma)
    assert abs(n[0] - 1) < 1e-9 and abs(n[1] - GAS.gamma) < 1e-4
    with pytest.raises(ValueError, match="gamma must be > 1"):
        tube_polytropic_constant(1.0, GAS.sigma, 1.0)


# ---------------------------------------------------------------- round: impedance limits
A_HOLE, L_PLATE = 10e-6, 20e-6  # a MEMS release hole (Kn = l / a = 0.007)


def test_round_poiseuille_resistance_and_inertance_at_low_s():
    ch = Channel.round(A_HOLE, L_PLATE)
    omega = _omega(1e-3, A_HOLE)
    z = channel_impedance(omega, ch, GAS)
    r_p = 8 * MU * L_PLATE / (math.pi * A_HOLE**4)
    m_p = 4 / 3 * RHO * L_PLATE / (math.pi * A_HOLE**2)
    print(f"s = 1e-3: Re Z = {z.real:.6e} Pa s/m^3 (Poiseuille {r_p:.6e}), "
          f"Im Z / omega = {z.imag / omega:.6e} kg/m^4 ((4/3) rho L / A = {m_p:.6e})")
    assert z.real == pytest.approx(r_p, rel=1e-6)
    assert z.imag / omega == pytest.approx(m_p, rel=1e-5)


def test_round_inertance_and_boundary_layer_at_high_s():
    a, length = 5e-3, 20e-3
    ch = Channel.round(a, length)
    for s in (1e3, 1e4):
        omega = _omega(s, a)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ModelValidityWarning)  # k a, |Gamma L| large
            z = channel_impedance(omega, ch, GAS)
        m0 = RHO * length / (math.pi * a**2)
        r_bl = length * math.sqrt(2 * omega * RHO * MU) / (math.pi * a**3)
        print(f"s = {s:g}: Re Z = {z.real:.6e} (boundary layer {r_bl:.6e}), "
              f"Im Z = {z.imag:.6e} (omega rho L / A + R_bl = {omega * m0 + r_bl:.6e})")
        assert z.real == pytest.approx(r_bl, rel=3 / s)  # 1/B = 1 + 2/beta + 3/beta^2
        assert z.imag == pytest.approx(omega * m0 + r_bl, rel=1e-2 / s)


# ---------------------------------------------------------------- slot
def test_slot_limits_use_the_slit_B_on_the_full_width():
    h, span, length = 5e-6, 500e-6, 10e-6
    ch = Channel.slot(h, span, length)
    omega = _omega(1e-3, 2 * h)
    z = channel_impedance(omega, ch, GAS)
    r_p = 12 * MU * length / (span * (2 * h) ** 3)
    m_p = 6 / 5 * RHO * length / (span * 2 * h)
    print(f"slot s = 1e-3: Re Z = {z.real:.6e} (12 mu L / (b (2h)^3) = {r_p:.6e}), "
          f"Im Z / omega = {z.imag / omega:.6e} ((6/5) rho L / A = {m_p:.6e})")
    assert z.real == pytest.approx(r_p, rel=1e-6)
    assert z.imag / omega == pytest.approx(m_p, rel=1e-5)
    # the line constant is the gap's B(s) of eq. (8), s on 2h
    omega = _omega(4.0, 2 * h)
    zl, _ = channel_line_constants(omega, ch, GAS, warn=False)
    assert zl == pytest.approx(1j * omega * RHO / (ch.area * B(4.0)), rel=1e-14)
    # high s: the boundary layer on both long walls
    h, span, length = 1e-3, 0.2, 5e-3
    ch = Channel.slot(h, span, length)
    omega = _omega(1e4, 2 * h)
    z = channel_impedance(omega, ch, GAS, warn=False)
    r_bl = length * math.sqrt(2 * omega * RHO * MU) / (4 * h**2 * span)
    print(f"slot s = 1e4: Re Z = {z.real:.6e} (boundary layer {r_bl:.6e})")
    assert z.real == pytest.approx(r_bl, rel=1e-3)


# ---------------------------------------------------------------- compliance
@pytest.mark.parametrize("shape", ["round", "slot"])
def test_compliance_isothermal_and_adiabatic_limits(shape):
    ch = Channel.round(1e-4, 1e-3) if shape == "round" else Channel.slot(1e-4, 1e-2, 1e-3)
    volume = ch.area * ch.length
    p0 = GAS.mean_pressure
    low = _omega(1e-4, ch.transverse)
    c_low = channel_admittance(low, ch, GAS) / (1j * low)
    high = _omega(3e3, ch.transverse)
    c_high = channel_admittance(high, ch, GAS, warn=False) / (1j * high)
    print(f"{shape}: C(s = 1e-4) p0 / V = {c_low * p0 / volume:.8f}, "
          f"C(s = 3e3) rho c^2 / V = {c_high * RHO * GAS.speed_of_sound**2 / volume:.6f}")
    assert c_low == pytest.approx(volume / p0, rel=1e-7)  # isothermal
    assert c_high == pytest.approx(volume / (RHO * GAS.speed_of_sound**2), rel=1e-3)
    for model, n in (("isothermal", 1.0), ("adiabatic", GAS.gamma)):
        c = channel_admittance(low, ch, GAS, model) / (1j * low)
        assert c == pytest.approx(volume / (n * p0), rel=1e-14)


# ---------------------------------------------------------------- transfer matrix
def test_transfer_matrix_is_reciprocal_and_tends_to_the_lumped_form():
    ch = Channel.round(2e-4, 1e-3, inner="flanged", outer="viscous")
    omega = 2 * np.pi * np.array([10.0, 1e3, 2e4])
    t = channel_transfer_matrix(omega, ch, GAS, warn=False)
    assert t.shape == (3, 2, 2)
    np.testing.assert_allclose(np.linalg.det(t), 1.0, atol=1e-12)  # reciprocity
    z = channel_impedance(omega, ch, GAS, warn=False)
    y = channel_admittance(omega, ch, GAS, warn=False)
    lumped = np.empty_like(t)
    lumped[:, 0, 0] = lumped[:, 1, 1] = 1 + z * y / 2
    lumped[:, 0, 1], lumped[:, 1, 0] = z, y
    zl, yl = channel_line_constants(omega, ch, GAS, warn=False)
    gl = np.abs(np.sqrt(zl * yl)) * ch.length
    err = np.abs(t - lumped).max(axis=(1, 2)) / np.abs(lumped).max(axis=(1, 2))
    print("|Gamma L| =", gl, " lumped error =", err)
    assert np.all(err < gl**2)  # second order in Gamma L
    assert gl[0] < 2e-3 and err[0] < 1e-5


def test_long_channel_is_a_cascade_of_short_ones():
    """T(L) = T(L/2)^2 exactly: the matrix is the line's, not a lumped approximation."""
    omega = 2 * np.pi * 3e3
    long = channel_transfer_matrix(omega, Channel.round(1e-3, 0.2), GAS, warn=False)
    half = channel_transfer_matrix(omega, Channel.round(1e-3, 0.1), GAS, warn=False)
    np.testing.assert_allclose(long, half @ half, rtol=1e-12, atol=1e-12 * np.abs(long).max())
    # a closed far end (U_out = 0): p_in / U_in = Z_c coth(Gamma L), the quarter-wave dip
    zl, yl = channel_line_constants(omega, Channel.round(1e-3, 0.2), GAS, warn=False)
    zc, g = np.sqrt(zl / yl), np.sqrt(zl * yl)
    assert long[0, 0] / long[1, 0] == pytest.approx(zc / np.tanh(g * 0.2), rel=1e-12)


# ---------------------------------------------------------------- slip
def test_tube_slip_against_the_radial_problem_and_the_poiseuille_factor():
    gas = air(pressure=2000.0)
    a = 2e-6
    kn = gas.mean_free_path() / a
    ch = Channel.round(a, 10e-6)
    omega = _omega(1e-3, a) * gas.density / RHO * MU / gas.viscosity  # s = 1e-3 in this gas
    z0 = channel_impedance(omega, ch, gas, "isothermal", warn=False)
    z1 = channel_impedance(omega, ch, gas, "isothermal", rarefaction="slip", warn=False)
    print(f"Kn = l/a = {kn:.4f}: Z_noslip / Z_slip = {z0.real / z1.real:.6f} "
          f"(1 + 4 Kn = {1 + 4 * kn:.6f})")
    assert z0.real / z1.real == pytest.approx(1 + 4 * kn, rel=1e-6)
    # moderate s: the closed form against solve_bvp with u(1) = -Kn u'(1)
    s = 3.0
    om = s**2 * gas.viscosity / (gas.density * a**2)
    zl, _ = channel_line_constants(om, ch, gas, "isothermal", rarefaction="slip", warn=False)
    b_slip = 1j * om * gas.density / (ch.area * zl)
    assert abs(b_slip - _bvp_mean(s, kn)) < 2e-7
    # the slot's slip is slip.py's B on the width 2h
    sl = Channel.slot(a, 100 * a, 10e-6)
    zl, _ = channel_line_constants(om, sl, gas, "isothermal", rarefaction="slip", warn=False)
    s2h = 2 * a * math.sqrt(gas.density * om / gas.viscosity)
    b_sl = 1j * om * gas.density / (sl.area * zl)
    assert b_sl == pytest.approx(slip_B(s2h, gas.mean_free_path() / (2 * a)), rel=1e-13)


# ---------------------------------------------------------------- end corrections
def test_end_corrections_and_their_sources():
    a = 1e-4
    ch = Channel.round(a, 1e-3)
    assert end_correction(ch, "flanged") == pytest.approx(8 * a / (3 * math.pi))
    assert end_correction(ch, "unflanged") == pytest.approx(0.6133 * a)
    assert end_correction(ch, "viscous") == pytest.approx(3 * math.pi * a / 16)
    # Sampson + Poiseuille (Dagan et al.) in the creeping limit with two viscous ends
    both = Channel.round(a, 1e-3, inner="viscous", outer="viscous")
    omega = _omega(1e-3, a)
    z = channel_impedance(omega, both, GAS)
    assert z.real == pytest.approx(8 * MU * 1e-3 / (math.pi * a**4) + 3 * MU / a**3, rel=1e-6)
    # a flanged end adds the radiation mass rho 8a/(3 pi) / A at high s
    fl = Channel.round(a, 1e-3, outer="flanged")
    omega = _omega(1e4, a)
    dz = (channel_impedance(omega, fl, GAS, warn=False)
          - channel_impedance(omega, ch, GAS, warn=False))
    assert dz.imag / omega == pytest.approx(RHO * 8 * a / (3 * math.pi) / (math.pi * a**2),
                                            rel=1e-3)


@pytest.mark.parametrize("w, b", [(1.0, 1.0), (0.2, 1.0), (0.01, 1.0)])
def test_slot_flanged_end_is_rayleighs_rectangular_piston(w, b):
    """The closed form against the quadrature of int int dS dS' / |r - r'| (the difference
    variables: 4 int int (w - u)(b - v) / sqrt(u^2 + v^2))."""
    ch = Channel.slot(w / 2, b, 1.0)
    integral = 4 * dblquad(lambda v, u: (w - u) * (b - v) / math.hypot(u, v), 0, w, 0, b,
                           epsabs=1e-13, epsrel=1e-11)[0]
    assert end_correction(ch, "flanged") == pytest.approx(integral / (2 * math.pi * w * b),
                                                          rel=1e-9)
    if w / b < 0.05:  # the long slot: (w / pi) (ln(2 b / w) + 1/2)
        assert end_correction(ch, "flanged") == pytest.approx(
            w / math.pi * (math.log(2 * b / w) + 0.5), rel=2 * w / b)


def test_a_disc_piston_gives_rayleighs_8a_over_3pi():
    """Rayleigh's integral for the disc, by quadrature in the difference variable (the overlap
    area of two unit discs at distance d is 2 acos(d/2) - (d/2) sqrt(4 - d^2))."""
    from scipy.integrate import quad

    def overlap(d):
        return 2 * math.acos(d / 2) - d / 2 * math.sqrt(4 - d * d)

    integral = quad(lambda d: overlap(d) * 2 * math.pi, 0, 2, epsabs=1e-14)[0]  # a = 1
    assert integral / (2 * math.pi * math.pi) == pytest.approx(8 / (3 * math.pi), rel=1e-10)
    assert end_correction(Channel.round(1.0, 1.0), "flanged") == pytest.approx(8 / (3 * math.pi))


# ---------------------------------------------------------------- bad inputs and warnings
@pytest.mark.parametrize("make, message", [
    (lambda: Channel.round(-1e-4, 1e-3),
     r"radius must be > 0 m \(valid range: \(0, inf\)\), got -0.0001"),
    (lambda: Channel.round(1e-4, 0.0), r"length must be > 0 m"),
    (lambda: Channel.round(float("nan"), 1e-3), r"radius must be finite and > 0 m, got nan"),
    (lambda: Channel.slot(1e-4, -1.0, 1e-3), r"span must be > 0 m"),
    (lambda: Channel.round(1e-4, 1e-3, inner="baffled"), r"end correction must be None, 'flanged'"),
    (lambda: Channel.round(1e-4, 1e-3, outer=-1e-5), r"outer end correction must be .* >= 0 m"),
    (lambda: Channel.slot(1e-4, 1e-2, 1e-3, inner="unflanged"), r"'unflanged' is for a round"),
    (lambda: Channel("square", 1e-3), r"shape must be 'round' or 'slot'"),
])
def test_bad_geometry_is_refused_naming_the_parameter(make, message):
    with pytest.raises(ValueError, match=message):
        make()


@pytest.mark.parametrize("omega, message", [
    (float("nan"), r"omega must be finite and nonzero .*got nan"),
    (-10.0, r"omega must be > 0 rad/s .*got -10.0"),
    (0.0, r"omega must be finite and nonzero"),
])
def test_bad_frequency_is_refused(omega, message):
    with pytest.raises(ValueError, match=message):
        channel_impedance(omega, Channel.round(1e-4, 1e-3), GAS)


def test_bad_types_and_options():
    ch = Channel.round(1e-4, 1e-3)
    with pytest.raises(TypeError, match="omega must be a number"):
        channel_impedance("100", ch, GAS)
    with pytest.raises(TypeError, match="radius must be a number"):
        Channel.round(True, 1e-3)
    with pytest.raises(TypeError, match="channel must be a Channel"):
        channel_impedance(100.0, 1e-4, GAS)
    with pytest.raises(TypeError, match="gas must be a Gas"):
        channel_impedance(100.0, ch, "air")
    with pytest.raises(ValueError, match="rarefaction must be None or 'slip' for a channel"):
        channel_impedance(100.0, ch, GAS, rarefaction="transition")
    with pytest.raises(ValueError, match="model must be one of"):
        channel_impedance(100.0, ch, GAS, "stokes")


def _warnings(call):
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        call()
    return [x for x in w if issubclass(x.category, ModelValidityWarning)]


@pytest.mark.parametrize("call, text", [
    (lambda: channel_impedance(2 * np.pi * 2e4, Channel.round(1e-3, 2e-3), GAS),
     r"reduced frequency k a = omega a / c0 = 0.37 exceeds 0.1"),
    (lambda: channel_impedance(100.0, Channel.round(1e-4, 5e-5), GAS),
     r"aspect ratio a / L = 2 exceeds 1 .*give end corrections"),
    (lambda: channel_impedance(2 * np.pi * 5e3, Channel.round(1e-3, 0.1), GAS),
     r"\|Gamma L\| = .* exceeds 0.1.*use channel_transfer_matrix"),
    (lambda: channel_admittance(100.0, Channel.slot(1e-4, 1e-3, 1e-3), GAS),
     r"slot span / width = 5 is below 10"),
    (lambda: channel_line_constants(100.0, Channel.round(1e-7, 1e-6), GAS),
     r"Knudsen number = mean free path / a = .* exceeds 0.01 \(a = 1e-07 m\)"),
])
def test_validity_warnings_name_the_number_at_the_users_line(call, text):
    w = _warnings(call)
    assert any(re.search(text, str(x.message)) for x in w), [str(x.message) for x in w]
    assert all(x.filename == __file__ for x in w)


def test_no_warning_inside_the_model_and_end_corrections_silence_the_aspect_ratio():
    assert not _warnings(lambda: channel_impedance(100.0, Channel.round(1e-4, 1e-3), GAS))
    short = Channel.round(1e-4, 5e-5, inner="flanged", outer="flanged")
    assert not _warnings(lambda: channel_transfer_matrix(100.0, short, GAS))


def test_complex_frequency_continues_the_matrix_analytically():
    """For eigenvalue searches: det T = 1 off the real axis too, and the reflection symmetry
    of a real time response, T(-conj omega) = conj T(omega); B_tube is the Womersley form of a
    complex s."""
    ch = Channel.round(1e-3, 0.05, inner="flanged", outer="flanged")
    omega = 2 * np.pi * 1e3 * (1 + 0.2j)
    t = channel_transfer_matrix(omega, ch, GAS, warn=False)
    assert abs(np.linalg.det(t) - 1) < 1e-12
    mirror = channel_transfer_matrix(-np.conj(omega), ch, GAS, warn=False)
    np.testing.assert_allclose(mirror, np.conj(t), rtol=1e-12)
    s = 3.0 * np.exp(0.2j)
    z = np.exp(3j * np.pi / 4) * s
    assert tube_B(s) == pytest.approx(1 - 2 * jv(1, z) / (z * jv(0, z)), rel=1e-13)
