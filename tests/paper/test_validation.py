"""The validation of :mod:`skfem_narrowgap.paper.validation` on synthetic rigs: measurements
made by the model itself with a known suspension, which the identification must recover
(the numbers of the real rigs are checked against independent computations in
test_reproduce.py, on the reproduction's own results)."""

import math

import numpy as np
import pytest

from skfem_narrowgap.paper.data import TRANSLATING_PANEL
from skfem_narrowgap.paper.experiments import translating_panel
from skfem_narrowgap.paper.validation import (
    DH0,
    RigOverGaps,
    Validation,
    fit_suspension,
    identify_mass,
    identify_stiffness,
)
from skfem_narrowgap.reference.rigid import RigidPanel

#: the widest gap, 50 mm, is just outside the narrow-gap limit g < 0.1 (Table I's too)
pytestmark = pytest.mark.filterwarnings("ignore::skfem_narrowgap._checks.ModelValidityWarning")

#: The synthetic rig's gaps, mm (the widest first, as in Tables I and II).
GAPS_MM = (50.0, 15.0, 6.0, 3.0)
#: Its true suspension: the translating panel's mass, a stiffness 20 % below the stated one.
MASS, STIFFNESS = TRANSLATING_PANEL.mass, 0.8 * TRANSLATING_PANEL.stiffness


def _loads(h_mm: float) -> tuple:
    """The paper's gap loads at h0 - DH0, h0, h0 + DH0 (series, viscothermal)."""
    return tuple(translating_panel(1e-3 * h_mm + d).gap_load for d in (-DH0, 0.0, DH0))


@pytest.fixture(scope="module")
def loads():
    return [_loads(h) for h in GAPS_MM]


@pytest.fixture(scope="module")
def measured(loads):
    """The 'measurements' of the rig with the true suspension: the phase resonance (Hz,
    brentq on Re D) and the damping ratio of the complex eigenvalue (%, continuation) of
    :class:`RigidPanel`, an algorithm independent of the validation's."""
    rows = []
    for h, (_, z, _) in zip(GAPS_MM, loads, strict=True):
        panel = RigidPanel(MASS, STIFFNESS, z)
        we = panel.eigenfrequency()
        rows.append((h, panel.phase_resonance() / (2 * math.pi), 100 * we.imag / abs(we)))
    return tuple(rows)


def _rig(mass, stiffness, measured, loads):
    return RigOverGaps(mass, stiffness, measured, {"paper": tuple(loads)})


@pytest.fixture(scope="module")
def wrong_stiffness(measured, loads):
    """The rig validated with the stiffness stated 30 % too high (the true mass): its
    rows and arrays."""
    result = Validation(("paper",))(_rig(MASS, 1.3 * STIFFNESS, measured, loads))
    return result.columns, result.arrays


def test_identification_inverts_the_phase_resonance():
    """K = omega^2 m + Re Z and m = (K - Re Z) / omega^2 put the phase resonance of
    RigidPanel (found by brentq) back on the given frequency."""
    z = translating_panel(4e-3).gap_load
    k = identify_stiffness(MASS, z, 4.0)
    assert RigidPanel(MASS, k, z).phase_resonance() / (2 * math.pi) == pytest.approx(
        4.0, rel=1e-12)
    m = identify_mass(STIFFNESS, z, 4.0)
    assert RigidPanel(m, STIFFNESS, z).phase_resonance() / (2 * math.pi) == pytest.approx(
        4.0, rel=1e-12)


def test_a_known_stiffness_is_recovered_from_the_widest_gap(wrong_stiffness):
    """The stiffness identified at the widest gap is the true one to 1e-8, though the stated
    one is 30 % off; so is every gap's own identification."""
    cols, arrays = wrong_stiffness
    assert float(arrays["paper__stiffness"]) == pytest.approx(STIFFNESS, rel=1e-8)
    assert float(arrays["paper__f_vacuum_hz"]) == pytest.approx(
        math.sqrt(STIFFNESS / MASS) / (2 * math.pi), rel=1e-8)
    assert cols["calibration"] == [True, False, False, False]
    f_vac = math.sqrt(STIFFNESS / MASS) / (2 * math.pi)
    assert np.allclose(cols["f_vacuum_alone_hz"], f_vac, rtol=1e-8, atol=0)


def test_the_other_gaps_are_predicted_exactly(wrong_stiffness, measured):
    """With the true suspension recovered, the predicted frequencies and damping ratios are
    the measurements: residuals below 1e-8 (the eigenvalue found by the secant method
    against the continuation's)."""
    cols, _ = wrong_stiffness
    assert np.allclose(cols["f_hz"], [f for _, f, _ in measured], rtol=1e-10, atol=0)
    assert np.allclose(cols["xi_pct"], [x for _, _, x in measured], rtol=1e-8, atol=0)
    assert max(abs(r) for r in cols["f_residual_pct"]) < 1e-8
    assert max(abs(r) for r in cols["xi_residual_pct"]) < 1e-6


def test_the_stiffness_fit_recovers_the_stiffness_and_the_mass_fit_the_mass(measured,
                                                                           loads):
    """Least squares over all gaps: the stiffness with the true mass, or the mass with the
    true stiffness, each from a start 30-40 % off; zero residuals."""
    at = [z for _, z, _ in loads]
    f = [f for _, f, _ in measured]
    k, f_k = fit_suspension("stiffness", MASS, 1.3 * STIFFNESS, at, f)
    assert k == pytest.approx(STIFFNESS, rel=1e-8)
    assert np.allclose(f_k, f, rtol=1e-9, atol=0)
    m, f_m = fit_suspension("mass", 1.4 * MASS, STIFFNESS, at, f)
    assert m == pytest.approx(MASS, rel=1e-8)
    assert np.allclose(f_m, f, rtol=1e-9, atol=0)


def test_a_wrong_mass_is_found_by_the_mass_fit_not_by_the_stiffness(measured, loads):
    """A rig stated with the true stiffness and a mass 40 % too high: the mass-only fit
    explains every gap (rms below 1e-8 %), the stiffness-only fit does not (a wrong mass
    changes the frequencies of the narrow gaps, where the gap's added mass dominates, less
    than those of the wide ones; one stiffness cannot do that)."""
    result = Validation(("paper",))(_rig(1.4 * MASS, STIFFNESS, measured, loads))
    assert float(result.arrays["paper__fit_mass__mass"]) == pytest.approx(MASS, rel=1e-8)
    assert float(result.arrays["paper__fit_mass__rms_pct"]) < 1e-8
    assert float(result.arrays["paper__fit_stiffness__rms_pct"]) > 1.0


def test_the_least_squares_fit_is_a_minimum(measured, loads):
    """With measurements the model cannot meet (the frequencies 2 % apart alternately), the
    fitted stiffness minimizes S(K) = sum (f_i(K) / f_meas,i - 1)^2, S from RigidPanel's
    phase resonances: S(K (1 +- 1e-4)) > S(K), and the central difference of S vanishes to
    below 1e-3 of the one-sided ones."""
    at = [z for _, z, _ in loads]
    f = np.array([f for _, f, _ in measured]) * (1 + 0.02 * np.array([1, -1, 1, -1]))
    k, f_k = fit_suspension("stiffness", MASS, STIFFNESS, at, f)

    def s(kk):
        return sum((RigidPanel(MASS, kk, z).phase_resonance() / (2 * math.pi) / fm - 1) ** 2
                   for z, fm in zip(at, f, strict=True))
    s0, s_plus, s_minus = s(k), s(k * (1 + 1e-4)), s(k * (1 - 1e-4))
    assert s_plus > s0 and s_minus > s0
    assert abs(s_plus - s_minus) < 1e-3 * (s_plus - s0)
    assert np.allclose(f_k, [RigidPanel(MASS, k, z).phase_resonance() / (2 * math.pi)
                             for z in at], rtol=1e-11, atol=0)


def test_sensitivities_against_recomputed_predictions(wrong_stiffness, measured, loads):
    """The first-order sensitivities against predictions recomputed with RigidPanel: the gap
    DH0 wider and narrower (central difference; the linearization's error is O((DH0/h0)^2),
    1e-3 at 3 mm), and the calibration frequency 1e-4 higher and lower (recalibrated)."""
    cols, arrays = wrong_stiffness
    k = float(arrays["paper__stiffness"])
    for i, (narrower, _, wider) in enumerate(loads):
        h = GAPS_MM[i]
        f = [RigidPanel(MASS, k, z).phase_resonance() for z in (narrower, wider)]
        xi = [(lambda w: w.imag / abs(w))(RigidPanel(MASS, k, z).eigenfrequency())
              for z in (narrower, wider)]
        f0, xi0 = 2 * math.pi * cols["f_hz"][i], cols["xi_pct"][i] / 100
        tol = 2 * (DH0 / (1e-3 * h)) ** 2
        assert cols["f_dh0_pct"][i] == pytest.approx(100 * (f[1] - f[0]) / 2 / f0, rel=tol)
        assert cols["xi_dh0_pct"][i] == pytest.approx(100 * (xi[1] - xi[0]) / 2 / xi0,
                                                      rel=tol)
    f_cal = measured[0][1]
    ks = [identify_stiffness(MASS, loads[0][1], f_cal * (1 + e)) for e in (-1e-4, 1e-4)]
    for i, (_, z, _) in enumerate(loads):
        w = [RigidPanel(MASS, kk, z).phase_resonance() for kk in ks]
        e_f = (w[1] - w[0]) / (2e-4 * 2 * math.pi * cols["f_hz"][i])
        assert cols["f_per_calibration"][i] == pytest.approx(e_f, rel=1e-6)
        xi = [(lambda we: we.imag / abs(we))(RigidPanel(MASS, kk, z).eigenfrequency())
              for kk in ks]
        e_xi = (xi[1] - xi[0]) / (2e-4 * cols["xi_pct"][i] / 100)
        assert cols["xi_per_calibration"][i] == pytest.approx(e_xi, rel=1e-5)
