"""One-third octave band levels of sound pressure (launch/bands.py).

References, independent of the code: the IEC 61260 base-10 centres and edges, the definition
of the sound pressure level, and scipy's adaptive quadrature of the band PSD.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from skfem_narrowgap.launch.bands import EXAMPLE_FAIRING_140DB, P_REF, BandSpectrum, band_centre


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


def test_one_band_given_twice_is_refused():
    """31.5 and 31.6 Hz are one band: counted twice in the OASPL but once in the PSD before."""
    with pytest.raises(ValueError, match=r"are the same one-third octave band"):
        BandSpectrum([31.5, 31.6], [100.0, 100.0])
