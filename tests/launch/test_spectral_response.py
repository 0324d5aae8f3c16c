"""Random response from transfer functions (launch/spectral_response.py,
launch/random_result.py).

Miles' equation for a single lightly damped mode under a flat base ASD is the reference:
for the base-excited oscillator (natural frequency f_n, damping ratio zeta, Q = 1/(2 zeta),
r = f/f_n) the relative displacement per unit base acceleration is
H_z = -1/(omega_n^2 (1 - r^2 + 2 i zeta r)) and the absolute acceleration transmissibility
T = (1 + 2 i zeta r)/(1 - r^2 + 2 i zeta r). Over (0, inf) (standard integrals
int dr/|D|^2 = int r^2 dr/|D|^2 = pi/(4 zeta)):

    int |T|^2 df = (pi/2) f_n Q (1 + 4 zeta^2),   int |H_z|^2 df = (pi/2) f_n Q / omega_n^4,

so Miles, G_rms = sqrt((pi/2) f_n Q ASD), is exact for the relative displacement and
exact up to the factor (1 + 4 zeta^2) for the absolute acceleration. A finite band
[f_1, f_2] truncates the tails: int_0^{f_1} |T|^2 df = f_1 (1 + O(r_1^2)) below, and
f_n (1/(3 r_2^3) + 4 zeta^2/r_2) above; for H_z the same times 1/omega_n^4, with
1/(5 r_2^5) for 1/(3 r_2^3) and no zeta^2 term. The tests predict the mean square with
these terms and allow the estimated sampling error plus the neglected O(r_1^3, r_2^-5)
terms (below 1e-6 here).
"""

import json
import math

import numpy as np
import pytest

from skfem_narrowgap.launch.spectra import G0, AccelerationSpectrum
from skfem_narrowgap.launch.spectral_response import random_response

F1, F2, ASD = 2.0, 2000.0, 0.04  # Hz, Hz, g^2/Hz
FLAT = AccelerationSpectrum([F1, F2], [ASD, ASD], name="flat")


def sdof(fn, zeta):
    """z: displacement relative to the base, x = z + u: absolute, u = -1/omega^2 the base
    displacement (m per m/s^2 of base acceleration)."""
    wn = 2 * np.pi * fn

    def transfer(f):
        f = np.asarray(f)[:, None]
        r = f / fn
        z = -1 / (wn**2 * (1 - r**2 + 2j * zeta * r))
        u = -1 / (2 * np.pi * f) ** 2
        return {"z": z, "x": z + u, "u": u}

    return transfer


@pytest.mark.parametrize("fn, zeta", [(50.0, 0.05), (120.0, 0.01), (333.0, 1e-3)])
def test_miles_equation(fn, zeta):
    res = random_response(sdof(fn, zeta), FLAT, outputs=["z"], acceleration=["x"],
                          relative={"z again": ("x", "u")}, tol=1e-5)
    wn, q = 2 * np.pi * fn, 1 / (2 * zeta)
    psd = ASD * G0**2
    miles = math.sqrt(math.pi / 2 * fn * q * psd)
    r1, r2 = F1 / fn, F2 / fn
    ms_z = psd * (math.pi / 2 * fn * q - fn * r1 - fn / (5 * r2**5)) / wn**4
    ms_a = psd * (math.pi / 2 * fn * q * (1 + 4 * zeta**2) - fn * r1
                  - fn * (1 / (3 * r2**3) + 4 * zeta**2 / r2))
    a_rms, z_rms = res.rms["x acceleration"][0], res.rms["z"][0]
    print(f"f_n {fn} Hz, zeta {zeta}: acceleration {a_rms:.7g} m/s^2, Miles {miles:.7g} "
          f"(ratio - 1 = {a_rms / miles - 1:.2e}, predicted {math.sqrt(ms_a) / miles - 1:.2e});"
          f" relative displacement {z_rms:.7g} m, Miles {miles / wn**2:.7g} "
          f"(ratio - 1 = {z_rms * wn**2 / miles - 1:.2e}, predicted "
          f"{math.sqrt(ms_z) * wn**2 / miles - 1:.2e}); {res.samples} samples")
    for got, ms, est in ((a_rms, ms_a, res.rms_error["x acceleration"][0]),
                         (z_rms, ms_z, res.rms_error["z"][0])):
        assert abs(got / math.sqrt(ms) - 1) <= est + 1e-6
        assert est <= 1e-5
    # Miles alone: within 2 zeta^2 (the (1 + 4 zeta^2) factor) + the band's truncation, RMS
    assert abs(a_rms / miles - 1) <= 2 * zeta**2 + 2 * zeta * r1 / math.pi + 1e-5
    np.testing.assert_allclose(res.rms["z again"], res.rms["z"], rtol=1e-12)
    assert res.converged and res.names == ["z", "x acceleration", "z again"]


def test_velocity_and_relative_quantities():
    # two outputs at two points: H_a = 1/(i omega + 1) (m/Pa), H_b = 0.5 H_a
    spec = AccelerationSpectrum([1.0, 100.0], [1.0, 1.0])

    def transfer(f):
        h = 1 / (1j * 2 * np.pi * np.asarray(f)[:, None] + 1.0) * np.array([[1.0, 2.0]])
        return {"a": h, "b": 0.5 * h}

    res = random_response(transfer, spec, velocity=["a"], relative={"gap": ("a", "b")},
                          gap_widths={"gap": 1e-3}, tol=1e-6)
    psd = G0**2
    # int |1/(1 + i w)|^2 df = [atan(w)]/(2 pi), int |i w/(1 + i w)|^2 df = df - that
    w1, w2 = 2 * np.pi, 200 * np.pi
    ms = psd * (math.atan(w2) - math.atan(w1)) / (2 * np.pi)
    ms_v = psd * 99.0 - ms
    np.testing.assert_allclose(res.rms["a"], np.sqrt(ms) * np.array([1, 2]), rtol=2e-6)
    np.testing.assert_allclose(res.rms["b"], 0.5 * np.sqrt(ms) * np.array([1, 2]), rtol=2e-6)
    np.testing.assert_allclose(res.rms["a velocity"], np.sqrt(ms_v) * np.array([1, 2]),
                               rtol=2e-6)
    np.testing.assert_allclose(res.rms["gap"], res.rms["b"], rtol=1e-12)
    np.testing.assert_allclose(res.closure("gap"), 3 * res.rms["gap"] / 1e-3, rtol=1e-14)
    assert res.units == {"a": "m", "b": "m", "a velocity": "m/s", "gap": "m"}


def test_result_tables_files_and_plot(tmp_path):
    res = random_response(sdof(80.0, 0.02), FLAT, outputs=["z"], relative={"gap": ("x", "u")},
                          gap_widths={"gap": 5e-3}, units={"z": "m", "x": "m", "u": "m"})
    d = res.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["quantities"]["gap"]["closure_3sigma"] == pytest.approx(
        [3 * res.rms["gap"][0] / 5e-3])
    assert d["samples"] == len(d["frequency_hz"]) == res.samples
    path = res.to_csv(tmp_path / "psd.csv")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    header = path.read_text().splitlines()[0].split(",")
    assert header[:3] == ["frequency_hz", "input_psd_g2_per_hz", "psd_z_m2_per_hz"]
    np.testing.assert_allclose(data[:, 0], res.frequency_hz)
    np.testing.assert_allclose(data[:, 2], res.psd["z"][:, 0])
    text = repr(res)
    assert "gap" in text and "% of 5 mm" in text and "3 sigma" in text
    png = tmp_path / "psd.png"
    fig = res.plot(["z", "gap"], path=png)
    assert png.stat().st_size > 1000 and len(fig.axes[0].lines) == 2


def test_bad_input():
    t = sdof(80.0, 0.02)
    with pytest.raises(ValueError, match=r"outputs: \['w'\] not among the transfer outputs"):
        random_response(t, FLAT, outputs=["w"])
    with pytest.raises(ValueError, match=r"relative\['g'\] must be a pair"):
        random_response(t, FLAT, relative={"g": "z"})
    with pytest.raises(ValueError, match="gap_widths: 'g' is not a relative quantity"):
        random_response(t, FLAT, gap_widths={"g": 1e-3})
    with pytest.raises(ValueError, match=r"gap_widths\['g'\] must be > 0 m"):
        random_response(t, FLAT, relative={"g": ("x", "u")}, gap_widths={"g": -1e-3})
    with pytest.raises(ValueError, match="does not overlap"):
        random_response(t, FLAT, band=(3000.0, 4000.0))
    with pytest.raises(TypeError, match="non-empty dict"):
        random_response(lambda f: {}, FLAT)
    with pytest.raises(ValueError, match="same points"):
        random_response(lambda f: {"a": np.ones((f.size, 2)), "b": np.ones((f.size, 1))}, FLAT,
                        relative={"g": ("a", "b")})


def test_a_closure_at_round_off_is_zero():
    """Two panels moving together (rigid hold-downs in vacuum): their difference is
    round-off, which ``relative_floor`` treats as zero instead of refining on noise."""
    rng = np.random.default_rng(1)

    def transfer(f):
        h = sdof(80.0, 0.01)(f)["z"]
        noise = 1 + 1e-13 * rng.standard_normal(h.shape)
        return {"a": h, "b": h * noise}

    res = random_response(transfer, FLAT, relative={"gap": ("a", "b")})
    assert res.converged and res.rms["gap"][0] == 0 and res.samples < 2000
    with pytest.raises(ValueError, match=r"relative_floor must lie in \[0.0, 0.001\]"):
        random_response(transfer, FLAT, relative_floor=0.5)


def test_progress_lines(capsys):
    seen = []
    random_response(sdof(80.0, 0.02), FLAT, outputs=["z"], progress=lambda i, n, v: seen.append(
        (i, n, v)))
    assert seen[0][0] == 1 and seen[0][1] is None and all(
        b[2] > a[2] for a, b in zip(seen[:-1], seen[1:], strict=True))
    random_response(sdof(80.0, 0.02), FLAT, outputs=["z"], progress=True)
    lines = capsys.readouterr().err.splitlines()
    assert lines[0].startswith("random response: pass 1, ") and "samples" in lines[0]
    assert "estimated RMS error" in lines[-1] and ", tol 0.001 (" in lines[-1]
    assert len(lines) == len(seen) and all("\r" not in line for line in lines)
