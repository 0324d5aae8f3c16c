"""The output of a random response (launch/random_result.py): CSV columns whose names read as
the quantity and its PSD unit, a PSD plot whose axis carries the real unit and whose legend
gives each RMS with its unit."""

import matplotlib
import numpy as np
import pytest

from skfem_narrowgap.launch.random_result import RandomResponse, psd_unit, psd_unit_slug
from skfem_narrowgap.launch.spectra import G0

matplotlib.use("Agg")

F = np.array([20.0, 100.0, 2000.0])  # Hz


def result(names, units, points):
    """A RandomResponse of flat PSDs (unit^2/Hz) under a base acceleration of 0.1 g^2/Hz."""
    return RandomResponse(
        frequency_hz=F, input_psd=np.full(3, 0.1 * G0**2), input_unit="m/s^2",
        input_name="GEVS", names=names, units=units,
        psd={n: np.full((3, k), 1e-8) for n, k in zip(names, points, strict=True)},
        rms={n: np.full(k, 1.5e-4) for n, k in zip(names, points, strict=True)},
        rms_error={n: np.full(k, 1e-4) for n, k in zip(names, points, strict=True)},
        gap_widths={"gap 0": 5e-3}, band=(20.0, 2000.0))


def test_csv_columns_read_as_quantity_and_unit(tmp_path):
    res = result(["gap 0", "F hold-down plate0", "a 0"], {"gap 0": "m",
                 "F hold-down plate0": "N", "a 0": "m/s^2"}, [1, 2, 1])
    path = res.to_csv(tmp_path / "psd.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert header == ["frequency_hz", "input_psd_g2_per_hz", "psd_gap_0_m2_per_hz",
                      "psd_f_hold_down_plate0_point0_n2_per_hz",
                      "psd_f_hold_down_plate0_point1_n2_per_hz", "psd_a_0_m2_per_s4_per_hz"]
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    np.testing.assert_allclose(data[:, 1], 0.1, rtol=1e-12)  # g^2/Hz, as the spec gives it


def test_psd_units():
    assert psd_unit_slug("m") == "m2_per_hz"
    assert psd_unit_slug("m/s^2") == "m2_per_s4_per_hz"
    assert psd_unit_slug("Pa") == "pa2_per_hz"
    assert psd_unit("m") == "m^2/Hz" and psd_unit("m/s^2") == "(m/s^2)^2/Hz"


@pytest.mark.parametrize("names, units, ylabel", [
    (["gap 0", "w 1"], {"gap 0": "m", "w 1": "m"}, "PSD (m^2/Hz)"),
    (["gap 0", "a 0"], {"gap 0": "m", "a 0": "m/s^2"},
     "PSD (each quantity's unit^2/Hz, in the legend)")])
def test_plot_axis_and_legend_carry_units(names, units, ylabel):
    res = result(names, units, [1, 1])
    ax = res.plot().axes[0]
    assert ax.get_ylabel() == ylabel
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    if len(set(units.values())) == 1:
        assert legend == ["gap 0: rms 0.00015 m", "w 1: rms 0.00015 m"]
    else:
        assert legend == ["gap 0: rms 0.00015 m [PSD in m^2/Hz]",
                          "a 0: rms 0.00015 m/s^2 [PSD in (m/s^2)^2/Hz]"]


def test_plot_runs_on_over_an_isolated_zero():
    """A band spectrum's input is zero at the exact band edge where it is read: the PSD line
    runs on across that sample (it used to break into pieces); a run of zeros stays a gap."""
    res = result(["gap 0"], {"gap 0": "m"}, [1])
    res.frequency_hz = np.array([20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0])
    res.psd = {"gap 0": np.array([[1e-8], [0.0], [1e-8], [1e-8], [0.0], [0.0], [1e-8]])}
    res.input_psd = np.ones(7)
    (line,) = res.plot().axes[0].lines
    np.testing.assert_array_equal(line.get_xdata(), [20.0, 31.5, 40.0, 50.0, 63.0, 80.0])
    np.testing.assert_array_equal(np.isnan(line.get_ydata()), [0, 0, 0, 1, 1, 0])
