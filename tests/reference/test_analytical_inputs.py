"""The analytical series (reference/panel_series.py) take omega as a number: a string such as
"5" is a TypeError naming omega, not parsed by NumPy's conversion to complex."""

import re
import warnings

import numpy as np
import pytest

from skfem_narrowgap import ModelValidityWarning
from skfem_narrowgap.reference.analytical import (
    rigid_panel_loads,
    rotating_panel_moment,
    translating_panel_force,
    translating_panel_pressure,
)

CALLS = [
    lambda om: translating_panel_force(om, 3e-3, 0.49, 0.49),
    lambda om: rotating_panel_moment(om, 3e-3, 0.49, 0.49),
    lambda om: translating_panel_pressure(0.0, 0.0, om, 3e-3, 0.49, 0.49),
    lambda om: rigid_panel_loads(om, 3e-3, 0.49, 0.49, w=1.0),
]


@pytest.mark.parametrize("call", CALLS, ids=["force", "moment", "pressure", "loads"])
@pytest.mark.parametrize("value, kind", [("5", "not a string"), (["5", "6"], "a string"),
                                         (True, "not a bool"), (None, "got None")])
def test_omega_that_is_no_number_is_a_type_error(call, value, kind):
    with pytest.raises(TypeError, match=rf"^omega must be a number.*{kind}"):
        call(value)


@pytest.mark.parametrize("call", CALLS, ids=["force", "moment", "pressure", "loads"])
def test_numbers_still_work(call):
    a, b = call(5.0), call(np.array([5.0]))
    assert np.all(np.isfinite(np.asarray(a, dtype=complex)))
    np.testing.assert_allclose(np.ravel(np.asarray(b, dtype=complex)),
                               np.ravel(np.asarray(a, dtype=complex)), rtol=1e-14)
    assert np.isfinite(complex(translating_panel_force(5.0 + 0.5j, 3e-3, 0.49, 0.49)))



SERIES = [
    lambda h0: translating_panel_force(2 * np.pi * 5.0, h0, 0.49, 0.49),
    lambda h0: rotating_panel_moment(2 * np.pi * 5.0, h0, 0.49, 0.49),
    lambda h0: translating_panel_pressure(0.0, 0.0, 2 * np.pi * 5.0, h0, 0.49, 0.49),
    lambda h0: rigid_panel_loads(2 * np.pi * 5.0, h0, 0.49, 0.49, w=1.0),
]


@pytest.mark.parametrize("call", SERIES)
@pytest.mark.parametrize("h0, number", [
    (1e-9, r"Knudsen number = mean free path / h0 = 66.6 exceeds 0.01"),
    (10.0, r"narrowness g = h0 / l = 20.4 exceeds 0.1 .*Is h0 in metres\?"),
])
def test_the_series_warn_outside_the_models_range(call, h0, number):
    """The check GapFE makes, at the user's line (they computed without a word before)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        call(h0)
    assert any(re.search(number, str(w.message)) for w in caught), caught
    assert {w.category for w in caught} == {ModelValidityWarning}
    assert {w.filename for w in caught} == {__file__}
