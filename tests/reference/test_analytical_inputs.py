"""The analytical series (reference/panel_series.py) take omega as a number: a string such as
"5" is a TypeError naming omega, not parsed by NumPy's conversion to complex."""

import numpy as np
import pytest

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
