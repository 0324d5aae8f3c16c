"""Bad transfers of a random response (launch/spectral_response.py, launch/sampling.py): a
transfer of the wrong shape, one that changes shape, and an undamped one are refused with a
message naming the output, the shape or the frequency; the sampler meets an unbounded peak
with UnboundedResponseError instead of numpy's LinAlgError."""

import numpy as np
import pytest

from skfem_narrowgap.launch.sampling import UnboundedResponseError, integrate_adaptive
from skfem_narrowgap.launch.spectra import AccelerationSpectrum
from skfem_narrowgap.launch.spectral_response import random_response

FLAT = AccelerationSpectrum([10.0, 1000.0], [0.04, 0.04], name="flat")


def undamped(fn=80.0):
    """A base-excited oscillator without damping: |H| grows without bound at fn."""
    wn = 2 * np.pi * fn

    def transfer(f):
        with np.errstate(divide="ignore"):  # infinite at fn, on purpose
            return {"z": (-1 / (wn**2 * (1 - (np.asarray(f) / fn) ** 2)))[:, None]}
    return transfer


def test_a_transfer_of_the_wrong_shape():
    with pytest.raises(ValueError, match=r"transfer output 'z' must have shape "
                                         r"\(n_frequencies, k\) = \(1, k\).*got shape \(1,\)"):
        random_response(lambda f: {"z": np.ones(np.size(f))}, FLAT)
    with pytest.raises(ValueError, match=r"got shape \(3, 1\) for 1 frequencies"):
        random_response(lambda f: {"z": np.ones((3, 1))}, FLAT)
    calls = []

    def growing(f):
        calls.append(f.size)
        return {"z": np.ones((f.size, len(calls)))}

    with pytest.raises(ValueError, match=r"transfer output .z. changed its number of "
                                         r"columns: 2 per frequency, 1 at the first call"):
        random_response(growing, FLAT)
    with pytest.raises(TypeError, match="transfer output 'z' must be a number"):
        random_response(lambda f: {"z": "1"}, FLAT)


def test_an_undamped_transfer_names_the_frequency():
    with pytest.raises(UnboundedResponseError, match=r"the response grows without bound "
                                                     r"near f = 80(\.0+\d*)? Hz .*undamped "
                                                     r"mode") as info:
        random_response(undamped(), FLAT)
    assert info.value.frequency_hz == pytest.approx(80.0, rel=1e-6)
    with pytest.raises(UnboundedResponseError, match=r"transfer output 'z' is not finite "
                                                     r"\(.*\) at f = 100 Hz: the response is "
                                                     r"unbounded there"):
        random_response(undamped(100.0), AccelerationSpectrum([50.0, 200.0], [0.1, 0.1]))


def test_the_sampler_alone():
    with pytest.raises(UnboundedResponseError, match="near f = 80"):
        integrate_adaptive(lambda f: (1 / (f - 80.0) ** 2)[:, None], lambda f: np.ones_like(f),
                           (10.0, 1000.0))
    with pytest.raises(ValueError, match=r"got nan in column 0 at f = "):
        integrate_adaptive(lambda f: np.full((f.size, 1), np.nan), lambda f: np.ones_like(f),
                           (10.0, 1000.0))


def test_an_initial_grid_beyond_the_size_limit():
    from skfem_narrowgap._checks import SizeLimitError

    with pytest.raises(SizeLimitError, match="points_per_decade gives 2,000,000,001 initial "
                                             "frequencies, more than the limit"):
        random_response(undamped(), FLAT, points_per_decade=10**9)
