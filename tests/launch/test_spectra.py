"""Launch spectra (launch/spectra.py, launch/bands.py): ASD tables, dB/oct slopes, band levels.

References, independent of the code: scipy's adaptive quadrature of the log-log interpolant
written out here; GEVS's overall level (14.1 g rms, NASA GSFC-STD-7000); the dB/oct example
of NAVMAT P-9492 (20-80 Hz +3 dB/oct, 80-350 Hz 0.04 g^2/Hz, 350-2000 Hz -3 dB/oct, "6.0
Grms"); the IEC 61260 base-10 centres and edges and the definition of the sound pressure level.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from skfem_narrowgap.launch.bands import EXAMPLE_FAIRING_140DB, P_REF, BandSpectrum, band_centre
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


def test_one_third_octave_bands():
    np.testing.assert_allclose(band_centre([31.5, 1000, 1250, 10000]),
                               [1000 * 10**-1.5, 1000, 1000 * 10**0.1, 10000], rtol=1e-14)
    s = BandSpectrum([100, 125, 160], [130.0, 127.0, 124.0])
    assert s.upper_hz[0] == pytest.approx(s.lower_hz[1], rel=1e-14)  # bands share edges
    assert s.upper_hz[0] / s.lower_hz[0] == pytest.approx(10**0.1, rel=1e-14)
    oaspl = 10 * math.log10(10**13 + 10**12.7 + 10**12.4)
    assert s.oaspl == pytest.approx(oaspl, abs=1e-12)
    for i in range(3):  # the constant PSD integrates to each band's mean square
        ms = quad(lambda f: float(s.psd(f)), s.lower_hz[i], s.upper_hz[i], epsrel=1e-12)[0]
        assert ms == pytest.approx(P_REF**2 * 10 ** (s.spl_db[i] / 10), rel=1e-10)
    assert s.psd(s.lower_hz[0] * 0.999) == 0 and s.psd(s.upper_hz[-1]) == 0
    assert s.rms == pytest.approx(P_REF * 10 ** (oaspl / 20), rel=1e-12)


def test_example_fairing_spectrum_is_140_db():
    e = EXAMPLE_FAIRING_140DB
    print(e, np.round(e.spl_db, 1))
    assert e.oaspl == pytest.approx(140.0, abs=1e-10)
    assert e.centre_hz[np.argmax(e.spl_db)] == pytest.approx(1000 * 10**-0.9, rel=1e-12)
    assert e.centre_hz[0] == pytest.approx(25.12, rel=1e-3) and e.centre_hz[-1] == 10000
    assert np.all(np.diff(np.log(e.centre_hz)) == pytest.approx(0.1 * math.log(10)))


def test_bad_band_tables():
    with pytest.raises(ValueError, match=r"centre_hz\[0\] = 110.0 Hz is not a one-third"):
        BandSpectrum([110, 125], [120.0, 120.0])
    with pytest.raises(ValueError, match="strictly increasing"):
        BandSpectrum([125, 100], [120.0, 120.0])
    with pytest.raises(ValueError, match=r"spl_db\[1\] = nan"):
        BandSpectrum([100, 125], [120.0, np.nan])
    with pytest.raises(ValueError, match="at least 1"):
        BandSpectrum([], [])
    with pytest.raises(ValueError, match="oaspl_db must be a finite"):
        EXAMPLE_FAIRING_140DB.scaled_to(float("inf"))


def test_two_flat_bands_that_differ_are_refused():
    """A log-log table cannot jump between two flat bands (it would silently become a slope
    across the second band); equal ones join."""
    with pytest.raises(ValueError, match=r"segments\[0\] and segments\[1\] are flat at 0.1 and "
                                         r"0.2 g\^2/Hz, meeting at 100 Hz"):
        AccelerationSpectrum.from_segments([(20, 100, 0.1), (100, 200, 0.2)])
    flat = AccelerationSpectrum.from_segments([(20, 100, 0.1), (100, 200, 0.1)])
    assert np.all(flat.asd_g2_hz == 0.1)


def test_one_band_given_twice_is_refused():
    """31.5 and 31.6 Hz are one band: counted twice in the OASPL but once in the PSD before."""
    with pytest.raises(ValueError, match=r"are the same one-third octave band"):
        BandSpectrum([31.5, 31.6], [100.0, 100.0])
