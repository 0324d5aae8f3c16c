"""Readable coupled modes (coupled/modes_result.py: CoupledModes): the repr table, to_csv and
to_dict, built from small known arrays (the expected numbers are what went in)."""

import json
import math

import numpy as np
import pytest

from skfem_narrowgap import CoupledModes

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


def test_modes_to_csv_round_trip(tmp_path, read_csv):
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
