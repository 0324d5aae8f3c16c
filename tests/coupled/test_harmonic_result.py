"""Readable results: repr tables, to_csv, to_dict and HarmonicResponse.plot.

The results are built from small known arrays (the expected numbers are what went in), plus
one real harmonic sweep and one real mode set on a coarse panel.
"""

import csv
import json
import math
import sys

import numpy as np
import pytest

from skfem_narrowgap import (
    PAPER_AIR,
    CoupledModes,
    HarmonicResponse,
    PointForce,
    RigidPanel,
    RigidPanelResponse,
    translating_panel_force,
)
from skfem_narrowgap.tables import complex_columns, format_table, jsonable, write_csv

# ------------------------------------------------------------------ known inputs
F_HZ = np.array([10.0, 25.5, 40.0])
XI = np.array([0.05, 0.2, 0.5])
F_VAC = np.array([20.0, 51.0, 40.0])  # with m_gen = 2 kg: added mass 6, 6, 0 kg
ADDED = np.array([6.0, 6.0, 0.0])
OMEGA = 2 * np.pi * F_HZ * (np.sqrt(1 - XI**2) + 1j * XI)


def known_modes(shear=True) -> CoupledModes:
    n = len(F_HZ)
    return CoupledModes(
        omega=OMEGA, vacuum_frequency_hz=F_VAC, generalized_mass=np.full(n, 2.0),
        plate_shapes=[np.ones((7, n), dtype=complex)],
        pressure_shapes=np.ones((5, n), dtype=complex),
        shear_wave_number=np.array([1.5, 2.5, 3.5]) if shear else None,
        residual=np.array([1e-12, np.nan, np.inf]), omega_change=np.array([1e-11, 2e-11, 0.0]),
        iterations=np.array([3, 4, 5]), omega_reduced=OMEGA * 1.01, tol=1e-10,
        vacuum_mode=np.array([0, 1, 2]), vacuum_share=np.array([0.99, 0.5, 0.123456]))


def read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


# ------------------------------------------------------------------ tables module
def test_tables_helpers():
    cols = complex_columns("omega", [1 + 2j], "rad_s")
    assert list(cols) == ["omega_re_rad_s", "omega_im_rad_s"]
    assert cols["omega_re_rad_s"].tolist() == [1.0] and cols["omega_im_rad_s"].tolist() == [2.0]
    assert list(complex_columns("h", [1j])) == ["h_re", "h_im"]
    assert jsonable({"a": np.array([1.5, np.nan, -np.inf]), "b": np.int64(2), "c": None,
                     "d": (np.float32(0.5), True)}) == {"a": [1.5, None, None], "b": 2,
                                                        "c": None, "d": [0.5, True]}
    with pytest.raises(TypeError, match="complex_columns"):
        jsonable(np.array([1j]))
    text = format_table(["a (Hz)", "b"], [[1.0, None], "...", [123.456, float("nan")]],
                        [".4g", ".2f"])
    assert text.splitlines() == ["  a (Hz)    b", "       1    -", "  ...",
                                 "   123.5  nan"]


def test_write_csv_round_trip(tmp_path):
    x = np.array([0.1, 1 / 3, np.nan, np.inf, -1e-300])
    path = write_csv(tmp_path / "t.csv", {"x_m": x, "n": np.arange(5), "none": None})
    assert path == tmp_path / "t.csv"
    header, data = read_csv(path)
    assert header == ["x_m", "n", "none"]
    np.testing.assert_array_equal(data[:, 0], x)  # repr(float) reads back exactly
    np.testing.assert_array_equal(data[:, 1], np.arange(5))
    assert np.isnan(data[:, 2]).all()
    assert path.read_text().splitlines()[3] == "nan,2,nan"
    with pytest.raises(TypeError, match="complex"):
        write_csv(tmp_path / "c.csv", {"z": np.array([1j])})
    with pytest.raises(ValueError, match="lengths"):
        write_csv(tmp_path / "c.csv", {"a": [1.0], "b": [1.0, 2.0]})


# ------------------------------------------------------------------ CoupledModes
def test_modes_repr_shows_the_numbers():
    text = repr(known_modes())
    lines = text.splitlines()
    assert lines[0] == "CoupledModes: 3 modes (tol 1e-10)"
    assert "f (Hz)" in lines[1] and "added mass (kg)" in lines[1] and "%" in lines[1]
    assert len(lines) == 2 + 3
    for i, line in enumerate(lines[2:]):
        tok = line.split()
        assert int(tok[0]) == i
        assert float(tok[1]) == pytest.approx(F_HZ[i], rel=1e-5)                 # .6g
        assert float(tok[2]) == pytest.approx(F_HZ[i] * math.sqrt(1 - XI[i] ** 2), rel=1e-5)
        assert float(tok[3]) == pytest.approx(100 * XI[i], rel=1e-3)              # .4g, %
        assert float(tok[4]) == pytest.approx(ADDED[i], rel=1e-4, abs=1e-9)       # .5g kg
        assert float(tok[5]) == pytest.approx(F_VAC[i], rel=1e-5)
        assert int(tok[6]) == i
    assert lines[-1].split()[-1] == "0.123"                                        # .3f
    assert "plate_shapes" not in text and len(text) < 600
    assert repr(known_modes().select([])) == "CoupledModes: 0 modes (tol 1e-10)"


def test_modes_repr_is_short_for_many_modes():
    n = 50
    om = 2 * np.pi * np.arange(1.0, n + 1) * (1 + 0.01j)
    m = CoupledModes(om, np.arange(1.0, n + 1), np.ones(n), [np.zeros((3, n))],
                     np.zeros((2, n)), None, np.zeros(n), np.zeros(n), np.ones(n, int),
                     om, 1e-9, np.arange(n), np.ones(n))
    lines = repr(m).splitlines()
    assert len(lines) == 2 + 15 + 1 + 4
    assert lines[-1].split()[0] == "49" and lines[17].strip() == "..."


def test_modes_to_csv_round_trip(tmp_path):
    path = known_modes().to_csv(tmp_path / "modes.csv")
    header, data = read_csv(path)
    assert data.shape == (3, len(header))
    col = {h: data[:, j] for j, h in enumerate(header)}
    for key in ("frequency_hz", "damping_ratio", "added_mass_kg", "vacuum_frequency_hz"):
        assert key in header
    np.testing.assert_allclose(col["frequency_hz"], F_HZ, rtol=1e-12)
    np.testing.assert_allclose(col["damping_ratio"], XI, rtol=1e-12)
    np.testing.assert_allclose(col["damped_frequency_hz"], F_HZ * np.sqrt(1 - XI**2),
                               rtol=1e-12)
    np.testing.assert_allclose(col["added_mass_kg"], ADDED, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(col["omega_re_rad_s"] + 1j * col["omega_im_rad_s"], OMEGA,
                               rtol=1e-12)
    np.testing.assert_allclose(col["omega_reduced_im_rad_s"], 1.01 * OMEGA.imag, rtol=1e-12)
    np.testing.assert_array_equal(col["vacuum_mode"], [0, 1, 2])
    np.testing.assert_array_equal(col["iterations"], [3, 4, 5])
    np.testing.assert_array_equal(col["shear_wave_number"], [1.5, 2.5, 3.5])
    np.testing.assert_array_equal(col["residual"], [1e-12, np.nan, np.inf])  # kept as-is
    assert "nan" in path.read_text() and "inf" in path.read_text()
    # a non-uniform gap: the shear wave number column is nan, not missing
    header2, data2 = read_csv(known_modes(shear=False).to_csv(tmp_path / "m2.csv"))
    assert header2 == header and np.isnan(data2[:, header.index("shear_wave_number")]).all()


def test_modes_to_dict_is_json_with_none_for_nan():
    d = known_modes().to_dict()
    text = json.dumps(d, allow_nan=False)
    back = json.loads(text)
    assert back["n_modes"] == 3 and back["tol"] == 1e-10
    assert back["residual"] == [1e-12, None, None]
    np.testing.assert_allclose(back["frequency_hz"], F_HZ, rtol=1e-12)
    np.testing.assert_allclose(back["omega_im_rad_s"], OMEGA.imag, rtol=1e-12)
    assert back["vacuum_mode"] == [0, 1, 2]
    assert "plate_shapes" not in back and "pressure_shapes" not in back
    assert known_modes(shear=False).to_dict()["shear_wave_number"] is None


# ------------------------------------------------------------------ HarmonicResponse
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


def test_response_to_csv_round_trip(tmp_path):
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


# ------------------------------------------------------------------ real results
def test_real_sweep_and_modes(tmp_path):
    from skfem_narrowgap import coupled_modes
    from skfem_narrowgap.paper.flexible_panel import panel_system

    system = panel_system(10e-3, 4)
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


# ------------------------------------------------------------------ RigidPanelResponse
def test_rigid_response_critically_damped():
    r = RigidPanelResponse(f_vacuum_hz=10.0, f_phase_hz=4.0, xi_phase=1.2, f_eig_hz=None,
                           f_damped_hz=None, xi_eig=None, f_amplitude_hz=None,
                           added_mass=15.25, omega_eig=None)
    text = repr(r)
    assert text.splitlines()[0] == "RigidPanelResponse"
    values = {ln[:30].strip(): ln[30:].split()[0] for ln in text.splitlines()[2:]}
    assert float(values["vacuum frequency"]) == 10.0
    assert float(values["damping at phase resonance"]) == pytest.approx(120.0)
    assert values["damped eigenfrequency"] == "-"
    assert float(values["added mass (inertia)"]) == 15.25
    d = r.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["f_eig_hz"] is None and d["omega_eig_re_rad_s"] is None
    assert d["xi_phase"] == 1.2 and d["added_mass"] == 15.25


def test_rigid_response_real(tmp_path):
    m, k, h0, lx = 2.516, 8 * 1178.0, 3e-3, 0.49

    def load(omega):
        return translating_panel_force(omega, h0, lx, lx, PAPER_AIR, model="viscothermal")

    r = RigidPanel(mass=m, stiffness=k, gap_load=load).response()
    header, data = read_csv(r.to_csv(tmp_path / "r.csv"))
    assert data.shape == (1, 10)
    col = dict(zip(header, data[0], strict=True))
    assert col["f_vacuum_hz"] == pytest.approx(math.sqrt(k / m) / (2 * math.pi), rel=1e-12)
    # phase resonance: K = (m + m_a) omega_p^2
    assert col["added_mass"] == pytest.approx(k / (2 * math.pi * col["f_phase_hz"]) ** 2 - m,
                                              rel=1e-12)
    we = complex(col["omega_eig_re_rad_s"], col["omega_eig_im_rad_s"])
    assert abs(we) / (2 * math.pi) == pytest.approx(col["f_eig_hz"], rel=1e-12)
    assert we.imag / abs(we) == pytest.approx(col["xi_eig"], rel=1e-12)
    line = next(ln for ln in repr(r).splitlines() if "vacuum frequency" in ln)
    assert float(line.split()[2]) == pytest.approx(math.sqrt(k / m) / (2 * math.pi), rel=1e-5)
    assert json.loads(json.dumps(r.to_dict(), allow_nan=False))["f_phase_hz"] == \
        col["f_phase_hz"]
