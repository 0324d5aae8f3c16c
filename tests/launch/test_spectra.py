"""Launch acceleration spectra (launch/spectra.py): ASD tables and dB/oct slopes.

References, independent of the code: scipy's adaptive quadrature of the log-log interpolant
written out here; GEVS's overall level (14.1 g rms, NASA GSFC-STD-7000); the dB/oct example
of NAVMAT P-9492 (20-80 Hz +3 dB/oct, 80-350 Hz 0.04 g^2/Hz, 350-2000 Hz -3 dB/oct, "6.0
Grms").
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from skfem_narrowgap.launch.spectra import G0, GEVS_COMPONENT_QUALIFICATION, AccelerationSpectrum


def loglog(f, fb, ab):
    """The ASD between breakpoints, straight on log-log axes (written out independently)."""
    i = max(0, min(len(fb) - 2, int(np.searchsorted(fb, f, side="right")) - 1))
    t = math.log(f / fb[i]) / math.log(fb[i + 1] / fb[i])
    return math.exp((1 - t) * math.log(ab[i]) + t * math.log(ab[i + 1]))


def test_gevs_component_qualification_is_14_1_grms():
    g = GEVS_COMPONENT_QUALIFICATION
    print(f"GEVS: {g.grms:.4f} g rms (tabulated 14.1)")
    assert abs(g.grms - 14.1) < 0.05  # the table's rounding
    assert g.rms == pytest.approx(g.grms * 9.80665, rel=1e-15)
    assert g.asd(30.0) == pytest.approx(loglog(30.0, [20, 50], [0.026, 0.16]), rel=1e-13)


@pytest.mark.parametrize("fb, ab", [
    ([20.0, 50.0, 800.0, 2000.0], [0.026, 0.16, 0.16, 0.026]),
    ([100.0, 1000.0], [0.1, 0.01]),            # slope exactly -1 (-3.01 dB/oct)
    ([100.0, 1000.0], [0.1, 0.01 * (1 + 1e-9)]),  # next to -1
    ([10.0, 15.0, 300.0], [1e-3, 2.0, 1e-4]),  # steep
])
def test_segment_integrals_are_exact(fb, ab):
    asd = AccelerationSpectrum(fb, ab)
    ref = [quad(lambda f: loglog(f, fb, ab), fb[i], fb[i + 1], epsrel=1e-13, limit=200)[0]
           for i in range(len(fb) - 1)]
    got = asd.segment_mean_squares
    print(fb, ab, got, ref)
    np.testing.assert_allclose(got, ref, rtol=1e-11)
    f = np.geomspace(fb[0], fb[-1], 57)
    np.testing.assert_allclose(asd.asd(f), [loglog(x, fb, ab) for x in f], rtol=1e-12)
    np.testing.assert_allclose(asd.psd(f), asd.asd(f) * G0**2, rtol=1e-15)
    assert asd.asd(fb[0] * 0.99) == 0 and asd.asd(fb[-1] * 1.01) == 0


def test_db_per_octave_segments_as_manuals_write_them():
    navmat = AccelerationSpectrum.from_segments(
        [(20, 80, "+3 dB/oct"), (80, 350, 0.04), (350, 2000, "-3 dB/oct")])
    # two octaves at 3 dB/oct below 80 Hz: 0.04 / 10**0.6
    assert navmat.asd_g2_hz[0] == pytest.approx(0.04 / 10**0.6, rel=1e-12)
    assert navmat.asd_g2_hz[-1] == pytest.approx(0.04 * (2000 / 350) ** (-3 / (10 * math.log10(2))),
                                                 rel=1e-12)
    ms = quad(lambda f: loglog(f, navmat.frequency_hz, navmat.asd_g2_hz), 20, 2000,
              points=[80, 350], epsrel=1e-12, limit=200)[0]
    print(f"NAVMAT P-9492 example: {navmat.grms:.4f} g rms (quoted 6.0)")
    assert navmat.grms == pytest.approx(math.sqrt(ms), rel=1e-11)
    assert abs(navmat.grms - 6.0) < 0.1  # the manual quotes two digits
    gevs = AccelerationSpectrum.from_segments(
        [(20, 50, "+6 dB/oct"), (50, 800, 0.16), (800, 2000, "-6 dB/oct")])
    assert abs(10 * math.log10(gevs.asd_g2_hz[0] / 0.026)) < 0.1  # GEVS's 0.026 at 20 Hz
    assert abs(gevs.grms - 14.1) < 0.1
    # a slope first, anchored on the flat band after it; a flat band last
    s = AccelerationSpectrum.from_segments([(10, 20, "-3 dB/oct"), (20, 40, 0.5)])
    assert s.asd_g2_hz[0] == pytest.approx(0.5 * 2 ** (3 / (10 * math.log10(2))), rel=1e-12)
    assert s.scaled(-3.0).asd_g2_hz[1] == pytest.approx(0.5 * 10 ** -0.3, rel=1e-14)


@pytest.mark.parametrize("f, a, match", [
    ([20.0, 10.0], [0.1, 0.1], r"strictly increasing: frequency_hz\[1\] = 10.0 Hz"),
    ([20.0, 20.0], [0.1, 0.1], "strictly increasing"),
    ([20.0, 50.0], [0.1, -0.1], r"asd_g2_hz\[1\] = -0.1 g\^2/Hz.*valid range: \(0, inf\)"),
    ([20.0, 50.0], [0.1, 0.0], r"asd_g2_hz\[1\] = 0.0"),
    ([20.0, np.nan], [0.1, 0.1], r"frequency_hz\[1\] = nan is not finite"),
    ([20.0, 50.0], [np.nan, 0.1], r"asd_g2_hz\[0\] = nan"),
    ([-1.0, 50.0], [0.1, 0.1], r"frequency_hz\[0\] = -1.0 Hz.*\(0, inf\)"),
    ([], [], "at least 2 frequencies"),
    ([20.0], [0.1], "at least 2 frequencies"),
    ([20.0, 50.0, 80.0], [0.1, 0.1], "one value per frequency"),
])
def test_bad_asd_tables(f, a, match):
    with pytest.raises(ValueError, match=match):
        AccelerationSpectrum(f, a)


def test_bad_segments():
    with pytest.raises(ValueError, match="empty table"):
        AccelerationSpectrum.from_segments([])
    with pytest.raises(ValueError, match="contiguous"):
        AccelerationSpectrum.from_segments([(20, 50, 0.1), (60, 80, 0.1)])
    with pytest.raises(ValueError, match="dB/oct"):
        AccelerationSpectrum.from_segments([(20, 50, "+6 dB per octave"), (50, 80, 0.1)])
    with pytest.raises(ValueError, match="only slopes"):
        AccelerationSpectrum.from_segments([(20, 50, "+6 dB/oct")])
    with pytest.raises(ValueError, match="more than 0.5 dB apart"):
        AccelerationSpectrum.from_segments([(20, 40, 0.1), (40, 80, "+6 dB/oct"), (80, 90, 0.1)])
    with pytest.raises(TypeError, match="a string"):
        AccelerationSpectrum(["20", "50"], [0.1, 0.1])


def test_two_flat_bands_that_differ_are_refused():
    """A log-log table cannot jump between two flat bands (it would silently become a slope
    across the second band); equal ones join."""
    with pytest.raises(ValueError, match=r"segments\[0\] and segments\[1\] are flat at 0.1 and "
                                         r"0.2 g\^2/Hz, meeting at 100 Hz"):
        AccelerationSpectrum.from_segments([(20, 100, 0.1), (100, 200, 0.2)])
    flat = AccelerationSpectrum.from_segments([(20, 100, 0.1), (100, 200, 0.1)])
    assert np.all(flat.asd_g2_hz == 0.1)
