"""Readable harmonic responses (coupled/harmonic_result.py: HarmonicResponse): the repr
table, to_csv, to_dict and plot.

The responses are built from small known arrays (the expected numbers are what went in), plus
one real harmonic sweep and one real mode set on a coarse panel.
"""

import json
import sys

import numpy as np
import pytest

from skfem_narrowgap import HarmonicResponse, PointForce, coupled_modes

FREQ = np.arange(1.0, 9.0)                                    # 8 frequencies, Hz
H1 = np.column_stack([1e-3 / FREQ * np.exp(-1j * np.pi * FREQ / 10),
                      2e-4 * np.exp(1j * np.pi / 3) * np.ones(8)])  # m/Pa
AMP = 2.0


def known_response(nan=False) -> HarmonicResponse:
    w1 = AMP * H1
    if nan:
        w1 = w1.copy()
        w1[4, 1] = complex(np.nan, 0.0)
    p = (10.0 + 1j * FREQ)[:, None]
    return HarmonicResponse(FREQ, None, None, [np.zeros((8, 0), complex), w1], p, "Pa", 0.25,
                            AMP)


def test_response_repr():
    lines = repr(known_response()).splitlines()
    assert lines[0].startswith("HarmonicResponse: 8 frequencies, 1 - 8 Hz, load in Pa "
                               "(amplitude 2), 0.25 s")
    assert "[0, 2] per plate, 1 pressure" in lines[1] and "no fields" in lines[1]
    assert "plate 1, point 0" in lines[2] and "(m/Pa)" in lines[3]
    rows = [ln.split() for ln in lines[4:]]
    assert [r[0] for r in rows] == ["1", "2", "3", "...", "7", "8"]
    for r in rows:
        if r[0] == "...":
            continue
        k = int(r[0]) - 1
        assert float(r[1]) == pytest.approx(1e-3 / FREQ[k], rel=1e-3)   # 4 digits
        assert float(r[2]) == pytest.approx(-18.0 * FREQ[k], abs=0.06)   # degrees
    assert len(repr(known_response())) < 800
    short = HarmonicResponse(FREQ[:2], None, None, [np.zeros((2, 0))], np.zeros((2, 0)), "N")
    assert len(repr(short).splitlines()) == 2


def test_response_to_csv_round_trip(tmp_path, read_csv):
    path = known_response(nan=True).to_csv(tmp_path / "h.csv")
    header, data = read_csv(path)
    assert header == ["frequency_hz", "w1_p0_re_m", "w1_p0_im_m", "w1_p1_re_m", "w1_p1_im_m",
                      "pressure_p0_re_pa", "pressure_p0_im_pa"]
    assert data.shape == (8, 7)
    np.testing.assert_allclose(data[:, 0], FREQ, rtol=1e-12)
    np.testing.assert_allclose(data[:, 1] + 1j * data[:, 2], AMP * H1[:, 0], rtol=1e-12)
    w = data[:, 3] + 1j * data[:, 4]
    assert np.isnan(data[4, 3]) and data[4, 4] == 0.0
    np.testing.assert_allclose(np.delete(w, 4), np.delete(AMP * H1[:, 1], 4), rtol=1e-12)
    np.testing.assert_allclose(data[:, 6], FREQ, rtol=1e-12)


def test_response_to_dict_is_json_with_none_for_nan():
    back = json.loads(json.dumps(known_response(nan=True).to_dict(), allow_nan=False))
    assert back["load_unit"] == "Pa" and back["transfer_unit"] == "m/Pa"
    assert back["load_amplitude_re"] == AMP and back["load_amplitude_im"] == 0.0
    assert back["n_plate_points"] == [0, 2] and back["n_pressure_points"] == 1
    assert back["fields_kept"] is False and back["seconds"] == 0.25
    assert back["w_re_m"][0] == [[] for _ in FREQ]
    w = np.array(back["w_re_m"][1], dtype=float) + 1j * np.array(back["w_im_m"][1])
    assert back["w_re_m"][1][4][1] is None
    np.testing.assert_allclose(w[:, 0], AMP * H1[:, 0], rtol=1e-12)
    np.testing.assert_allclose(np.array(back["pressure_im_pa"])[:, 0], FREQ, rtol=1e-12)
    assert "displacement" not in back and "pressure" not in back


def test_response_plot():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = known_response().plot(plate=1)
    try:
        assert len(fig.axes) == 2
        mag, ph = fig.axes
        assert mag.get_yscale() == "log"
        assert "m/Pa" in mag.get_ylabel() and "deg" in ph.get_ylabel()
        assert "Hz" in ph.get_xlabel()
        assert len(mag.get_lines()) == 2
        for k in range(2):
            np.testing.assert_allclose(mag.get_lines()[k].get_xdata(), FREQ)
            np.testing.assert_allclose(mag.get_lines()[k].get_ydata(), np.abs(H1[:, k]),
                                       rtol=1e-12)
        np.testing.assert_allclose(ph.get_lines()[0].get_ydata(), -18.0 * FREQ, rtol=1e-12)
        np.testing.assert_allclose(ph.get_lines()[1].get_ydata(), 60.0, rtol=1e-12)
        fig2, axes = plt.subplots(1, 2)
        assert known_response().plot(1, points=[1], ax=axes) is fig2
        assert len(axes[0].get_lines()) == 1
        plt.close(fig2)
    finally:
        plt.close(fig)
    with pytest.raises(ValueError, match="no output points"):
        known_response().plot(plate=0)
    with pytest.raises(ValueError, match="points"):
        known_response().plot(plate=1, points=[2])


def test_response_plot_without_matplotlib(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    with pytest.raises(ImportError, match=r'pip install "skfem-narrowgap\[figures\]"'):
        known_response().plot(plate=1)


def test_real_sweep_and_modes(tmp_path, paper_panel, read_csv):
    system = paper_panel(10e-3, 4)
    h = system.harmonic_response([5.0, 10.0], PointForce((0.3, 0.2), amplitude=3.0),
                                 plate_points=[[0.3], [0.2]])
    text = repr(h)
    assert "2 frequencies, 5 - 10 Hz, load in N (amplitude 3)" in text and "m/N" in text
    header, data = read_csv(h.to_csv(tmp_path / "h.csv"))
    np.testing.assert_allclose(data[:, 1] + 1j * data[:, 2], h.w[0][:, 0], rtol=1e-12)
    json.dumps(h.to_dict(), allow_nan=False)
    m = coupled_modes(system, 2)
    lines = repr(m).splitlines()
    assert len(lines) == 2 + 2
    for i in range(2):
        assert float(lines[2 + i].split()[1]) == pytest.approx(m.frequency_hz[i], rel=1e-5)
    assert json.loads(json.dumps(m.to_dict(), allow_nan=False))["n_modes"] == 2
