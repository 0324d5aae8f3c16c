"""Adaptive PSD integrals (launch/sampling.py) against integrals computed here independently.

References: scipy's adaptive quadrature (with the resonance as a break point) and a very fine
uniform trapezoid grid of the same integrand; uniform sampling with 10x the adaptive samples;
the exact integral of a Lorentzian. The transfer functions are single lightly damped modes
(half-power bandwidth 2 zeta f_n, down to 0.01 Hz) and sums of modes.
"""

import warnings

import numpy as np
import pytest
from scipy.integrate import quad

from skfem_narrowgap.launch.bands import BandSpectrum
from skfem_narrowgap.launch.sampling import SamplingWarning, integrate_adaptive

BAND = (20.0, 2000.0)


def flat(f):
    return np.where((f >= BAND[0]) & (f <= BAND[1]), 1.0, 0.0)


def modes(f, fn, zeta, gain=None):
    """|sum_j g_j / (fn_j^2 (1 - r_j^2 + 2 i zeta_j r_j))|^2 (m^2 per (m/s^2)^2 like)."""
    f = np.asarray(f, dtype=float)[:, None]
    fn, zeta = np.atleast_1d(fn), np.atleast_1d(zeta)
    g = np.ones(fn.size) if gain is None else np.asarray(gain)
    r = f / fn
    h = (g / (fn**2 * (1 - r**2 + 2j * zeta * r))).sum(axis=1)
    return np.abs(h) ** 2


def reference(fn, zeta, gain=None):
    """scipy's quad on pieces: +-200 half-bandwidths around each resonance, and between."""
    fn, zeta = np.atleast_1d(fn), np.atleast_1d(zeta)
    cuts = [BAND[0], BAND[1]]
    for f, z in zip(fn, zeta, strict=True):
        cuts += [f - 200 * z * f, f - 3 * z * f, f, f + 3 * z * f, f + 200 * z * f]
    cuts = np.unique(np.clip(cuts, *BAND))
    return sum(quad(lambda x: modes([x], fn, zeta, gain)[0], a, b, limit=500, epsabs=0,
                    epsrel=1e-13)[0] for a, b in zip(cuts[:-1], cuts[1:], strict=True))


@pytest.mark.parametrize("fn, zeta", [(100.0, 0.01), (137.3, 1e-3), (511.7, 1e-4),
                                      (1234.5, 1e-5)])
def test_one_mode_against_quadrature_and_fine_grids(fn, zeta):
    res = integrate_adaptive(lambda f: modes(f, fn, zeta)[:, None], flat, BAND, tol=1e-3)
    exact = reference(fn, zeta)
    fine = np.linspace(*BAND, 4_000_001)
    uniform_fine = np.trapezoid(modes(fine, fn, zeta), fine)
    n10 = 10 * res.frequency_hz.size
    grid10 = np.linspace(*BAND, n10)
    uniform10 = np.trapezoid(modes(grid10, fn, zeta), grid10)
    err = abs(res.value[0] / exact - 1)
    print(f"fn {fn} Hz, zeta {zeta:g} (bandwidth {2 * zeta * fn:.3g} Hz): {res.frequency_hz.size}"
          f" samples in {res.batches} batches; rel. error {err:.2e}, estimate "
          f"{res.error_estimate[0] / exact:.2e}; 4e6-point grid {uniform_fine / exact - 1:.1e};"
          f" uniform {n10} points {uniform10 / exact - 1:.1e}")
    assert res.converged
    assert abs(uniform_fine / exact - 1) < 1e-6 * max(1.0, (1e-3 / zeta) ** 2)
    assert err < 1e-5
    assert abs(res.value[0] / uniform_fine - 1) < 1e-5 + abs(uniform_fine / exact - 1)
    assert res.error_estimate[0] >= abs(res.value[0] - exact)  # the estimate bounds the error
    assert res.rms_relative_error[0] <= 1e-3
    assert err < abs(uniform10 / exact - 1)  # better than 10x the samples, uniformly spaced


def test_several_modes_and_columns():
    fn, zeta = [47.0, 47.9, 330.0, 1711.0], [2e-3, 5e-3, 1e-4, 3e-4]
    gains = [[1.0, 1.0, 1.0, 1.0], [1.0, -0.5, 1e-2, 3.0]]

    def resp(f):
        return np.stack([modes(f, fn, zeta, g) for g in gains], axis=1)

    res = integrate_adaptive(resp, flat, BAND, tol=1e-4)
    exact = np.array([reference(fn, zeta, g) for g in gains])
    print("several modes:", res.frequency_hz.size, "samples, rel. errors",
          res.value / exact - 1, "estimates", res.error_estimate / exact)
    assert np.all(np.abs(res.value / exact - 1) < 1e-6)
    assert np.all(res.error_estimate >= np.abs(res.value - exact))
    assert np.all(np.diff(res.frequency_hz) > 0)


def test_a_peak_between_the_initial_samples_is_found():
    # bandwidth 0.002 Hz, far narrower than the initial cells (~20 Hz): the Lorentzian fit
    fn, zeta = 777.77, 1.3e-6
    res = integrate_adaptive(lambda f: modes(f, fn, zeta)[:, None], flat, BAND, tol=1e-3,
                             points_per_decade=8)
    exact = reference(fn, zeta)
    print(f"hidden peak: {res.frequency_hz.size} samples, error {res.value[0] / exact - 1:.1e}")
    assert abs(res.value[0] / exact - 1) < 1e-4
    near = np.abs(res.frequency_hz - fn) < 2 * zeta * fn
    assert near.sum() >= 3


def test_band_edges_of_a_band_spectrum():
    s = BandSpectrum([100, 125, 160, 200], [120.0, 130.0, 125.0, 110.0])
    res = integrate_adaptive(lambda f: np.ones((f.size, 1)), s.psd, s.band,
                             breakpoints=s.breakpoints, tol=1e-6)
    # Simpson in ln f of a constant PSD (G = S f = S e^u): exact to h^4 / 2880 per cell
    exact = s.mean_squares.sum()
    assert res.value[0] == pytest.approx(exact, rel=1e-10)
    assert res.error_estimate[0] >= abs(res.value[0] - exact)
    lorentz = integrate_adaptive(lambda f: (1.0 / ((f - 150.0) ** 2 + 0.01))[:, None],
                                 lambda f: np.ones_like(f), (1.0, 1e4), tol=1e-5)
    exact = (np.arctan((1e4 - 150) / 0.1) - np.arctan((1.0 - 150) / 0.1)) / 0.1
    print(f"Lorentzian b = 0.1 Hz on (1, 1e4) Hz: {lorentz.frequency_hz.size} samples, error "
          f"{lorentz.value[0] / exact - 1:.1e}, estimate {lorentz.error_estimate[0] / exact:.1e}")
    assert abs(lorentz.value[0] - exact) <= lorentz.error_estimate[0] <= 2e-5 * exact


def test_zero_columns_and_the_sample_cap():
    res = integrate_adaptive(lambda f: np.zeros((f.size, 2)), flat, BAND)
    assert res.converged and np.all(res.value == 0) and np.all(res.rms_relative_error == 0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = integrate_adaptive(lambda f: modes(f, 100.0, 1e-4)[:, None], flat, BAND,
                                 max_samples=60)
    assert not res.converged and caught and caught[0].category is SamplingWarning
    assert "max_samples = 60" in str(caught[0].message)


def test_bad_input():
    ok = (lambda f: np.ones((f.size, 1)), flat)
    with pytest.raises(ValueError, match=r"band must be \(low, high\)"):
        integrate_adaptive(*ok, (100.0, 20.0))
    with pytest.raises(ValueError, match=r"band must be > 0 Hz \(valid range: \(0, inf\)\)"):
        integrate_adaptive(*ok, (-1.0, 20.0))
    with pytest.raises(ValueError, match=r"tol must lie in \[1e-08, 0.1\]"):
        integrate_adaptive(*ok, BAND, tol=0.5)
    with pytest.raises(ValueError, match="points_per_decade must be an integer >= 2"):
        integrate_adaptive(*ok, BAND, points_per_decade=1)
    with pytest.raises(ValueError, match="real values >= 0"):
        integrate_adaptive(lambda f: -np.ones((f.size, 1)), flat, BAND)
    with pytest.raises(ValueError, match="real values >= 0"):
        integrate_adaptive(lambda f: np.full((f.size, 1), np.nan), flat, BAND)
    with pytest.raises(ValueError, match=r"shape \(n_frequencies, k\)"):
        integrate_adaptive(lambda f: np.ones((3, 1)), flat, BAND)


def test_progress_lines_show_the_error_against_tol(capsys):
    """progress=True: a line per pass with the samples so far and the largest estimated
    relative RMS error against tol (the total is not known in advance); the last line's
    error is within tol. A callback still gets (pass, None, samples)."""
    seen = []
    res = integrate_adaptive(lambda f: modes(f, 80.0, 0.02)[:, None], flat, BAND, tol=1e-3,
                             progress=True, label="sampling")
    integrate_adaptive(lambda f: modes(f, 80.0, 0.02)[:, None], flat, BAND, tol=1e-3,
                       progress=lambda i, n, v: seen.append((i, n, v)))
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == res.batches == len(seen)
    assert lines[0].startswith("sampling: pass 1, ") and ", tol 0.001 (" in lines[0]
    last = lines[-1].split("estimated RMS error ")[1].split(",")[0]
    assert float(last) == pytest.approx(float(np.max(res.rms_relative_error)), rel=0.05)
    assert float(last) <= 1e-3 and f"{res.frequency_hz.size} samples" in lines[-1]
    assert seen[-1] == (res.batches, None, float(res.frequency_hz.size))
