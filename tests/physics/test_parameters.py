"""The dimensionless parameters (physics/parameters.py, eq. 4) and the validity warnings."""

import re
import warnings

import numpy as np
import pytest

from skfem_narrowgap._checks import ModelValidityWarning
from skfem_narrowgap.physics.gas import PAPER_AIR, air
from skfem_narrowgap.physics.parameters import (
    check_validity,
    dimensionless_parameters,
    gap_validity_warnings,
)


def test_dimensionless_parameters_translating_panel():
    # the paper (3.1): "s varied between 1.9 and 100" over gaps 3-50 mm and the frequency
    # range of interest 1-10 Hz: s(3 mm, 1 Hz) and s(50 mm, 10 Hz)
    p3 = dimensionless_parameters(2 * np.pi * 1.0, 3e-3, 0.49)
    p50 = dimensionless_parameters(2 * np.pi * 10.0, 50e-3, 0.49)
    assert p3.s == pytest.approx(1.9, abs=0.05)
    assert p50.s == pytest.approx(100, rel=0.02)
    # rotating panel (3.2): "between 1.9 and 55" over 1-3 Hz
    assert dimensionless_parameters(2 * np.pi * 3.0, 50e-3, 0.835).s == pytest.approx(55, abs=1)
    assert p3.g == pytest.approx(3e-3 / 0.49) and p3.a == 1.0
    assert p3.k == pytest.approx(2 * np.pi * 3e-3 / 340)


def test_validity_warnings_name_the_number():
    with pytest.warns(ModelValidityWarning, match="narrowness g"):
        check_validity(10.0, 0.2, 0.5)
    with pytest.warns(ModelValidityWarning, match="reduced frequency k"):
        check_validity(2 * np.pi * 20e3, 1e-3, 1.0)
    with pytest.warns(ModelValidityWarning, match="Knudsen"):
        check_validity(10.0, 1e-3, 1.0, air(10.0))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert check_validity(2 * np.pi * 5, 3e-3, 0.49) == []


def test_gap_validity_warnings_knudsen_66():
    # h0 = 1 nm: mean free path of air at 1 atm ~ 65-70 nm (kinetic theory), Kn ~ 66
    with pytest.warns(ModelValidityWarning, match=r"^Knudsen number = mean free path / h0 = ")\
            as rec:
        messages = gap_validity_warnings(1e-9, 0.49)
    assert len(messages) == 1 and len(rec) == 1
    kn = float(messages[0].split(" = ")[2].split()[0])
    assert 60 < kn < 75
    assert "free-molecular" in messages[0]


def test_gap_validity_warnings_reduced_frequency_at_1_ghz():
    gas, h0, f = PAPER_AIR, 2.7e-3, 1e9
    k = 2 * np.pi * f * h0 / gas.speed_of_sound  # 4.99e4, the definition of eq. (4)
    with pytest.warns(ModelValidityWarning,
                      match=rf"reduced frequency k = .* = {re.escape(f'{k:.3g}')} exceeds"):
        messages = gap_validity_warnings(h0, 0.49, gas, frequency_hz=[10.0, f])
    assert len(messages) == 1 and "f = 1e+09 Hz" in messages[0]
    # check_validity names it as well
    with pytest.warns(ModelValidityWarning,
                      match=rf"reduced frequency k = .* = {re.escape(f'{k:.3g}')}"):
        check_validity(2 * np.pi * f, h0, 0.49)
    with pytest.warns(ModelValidityWarning, match=r"Knudsen number = .* = 6\d\.\d exceeds"):
        check_validity(2 * np.pi * 10.0, 1e-9, 0.49)


def test_gap_validity_warnings_narrowness_and_quiet_case():
    with pytest.warns(ModelValidityWarning, match=r"narrowness g = h0 / l = 6.12 .* metres\?"):
        gap_validity_warnings(3.0, 0.49)
    # a variable gap: the largest width enters g, the smallest the Knudsen number
    with pytest.warns(ModelValidityWarning) as rec:
        messages = gap_validity_warnings(np.array([1e-9, 0.2]), 0.49)
    assert [m.split(" = ")[0] for m in messages] == ["narrowness g", "Knudsen number"]
    assert len(rec) == 2
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert gap_validity_warnings(3e-3, 0.49, air(), frequency_hz=100.0) == []


def _helper_warning():
    return gap_validity_warnings(1e-9, 0.49, stacklevel=2)


def test_gap_validity_warnings_stacklevel_points_at_the_caller():
    with pytest.warns(ModelValidityWarning) as rec:
        gap_validity_warnings(1e-9, 0.49)
    assert rec[0].filename == __file__
    with pytest.warns(ModelValidityWarning) as rec:
        line = _line() + 1
        _helper_warning()
    assert rec[0].filename == __file__ and rec[0].lineno == line


def _line():
    import inspect

    return inspect.currentframe().f_back.f_lineno


@pytest.mark.parametrize("kwargs, exc, match", [
    ({"h0": "3e-3"}, TypeError, "h0 must be a number"),
    ({"h0": -1.0}, ValueError, r"h0 must be > 0 m"),
    ({"half_width": 0.0}, ValueError, r"half_width must be > 0 m"),
    ({"frequency_hz": "5"}, TypeError, "frequency_hz must be a number"),
    ({"frequency_hz": True}, TypeError, "frequency_hz must be a number"),
    ({"frequency_hz": -5.0}, ValueError, r"frequency_hz must be > 0 Hz"),
    ({"gas": "air"}, TypeError, "gas must be a Gas"),
])
def test_gap_validity_warnings_bad_input(kwargs, exc, match):
    args = {"h0": 3e-3, "half_width": 0.49, **kwargs}
    with pytest.raises(exc, match=match):
        gap_validity_warnings(**args)
