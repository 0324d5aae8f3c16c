"""The result tables (skfem_narrowgap/tables.py): complex columns, JSON-ready values, text
tables and CSV files, against the known arrays that went in."""

import numpy as np
import pytest

from skfem_narrowgap.tables import complex_columns, format_table, jsonable, write_csv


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


def test_write_csv_round_trip(tmp_path, read_csv):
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
