"""Bad inputs of the spectra (launch/spectra.py, launch/bands.py): a NaN, infinite or
negative frequency is refused, not read as "outside the table" (0.0); a band level whose mean
square overflows is refused, one above 194 dB (1 atm rms) warns."""

import numpy as np
import pytest

from skfem_narrowgap import ModelValidityWarning
from skfem_narrowgap.launch.bands import BandSpectrum
from skfem_narrowgap.launch.spectra import GEVS_COMPONENT_QUALIFICATION as GEVS


@pytest.mark.parametrize("f, at", [(float("nan"), "frequency_hz = nan"),
                                   ([100.0, float("inf")], r"frequency_hz\[1\] = inf"),
                                   ([-5.0], r"frequency_hz\[0\] = -5.0")])
def test_spectra_refuse_frequencies_that_are_not(f, at):
    message = rf"{at} Hz is not valid: a frequency is a finite number >= 0 Hz"
    with pytest.raises(ValueError, match=message):
        GEVS.asd(f)
    with pytest.raises(ValueError, match=message):
        GEVS.psd(f)
    with pytest.raises(ValueError, match=message):
        BandSpectrum([100, 125], [130.0, 130.0]).psd(f)
    with pytest.raises(TypeError, match="frequency_hz must be a number"):
        GEVS.asd("100")
    assert GEVS.asd([0.0, 3000.0]).tolist() == [0.0, 0.0]  # outside the table: zero


def test_band_levels_within_range():
    with pytest.raises(ValueError, match=r"spl_db\[0\] = 1000000.0 dB re 20 uPa is not valid: "
                                         r"a band level is at most 300 dB"):
        BandSpectrum([100, 125], [1e6, 1e6])
    with pytest.raises(ValueError, match=r"spl_db\[0\] = 399.98"):
        BandSpectrum([100, 125], [130.0, 130.0]).scaled_to(403.0)
    with pytest.warns(ModelValidityWarning, match=r"band level spl_db\[1\] = 200 dB exceeds "
                                                  r"194 dB re 20 uPa .*linear acoustics"
                      ) as caught:
        s = BandSpectrum([100, 125], [150.0, 200.0])
    assert caught[0].filename == __file__
    assert np.isfinite(s.rms)
