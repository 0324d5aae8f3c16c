"""The shared input checks (skfem_narrowgap/_checks.py): one clear error per bad input;
strings and bools are no numbers."""

import numpy as np
import pytest

from skfem_narrowgap._checks import check_finite, check_in_range, check_nonnegative, check_positive

NOT_NUMBERS = ["5", b"5", None, True, False, np.True_, np.array([True, False]), [1.0, True],
               [[2.0], [np.False_]], ["5"]]
CHECKS = [
    lambda v: check_positive("frequency", v, "Hz"),
    lambda v: check_nonnegative("frequency", v, "Hz"),
    lambda v: check_finite("frequency", v),
    lambda v: check_in_range("frequency", v, 0.0, 10.0, "Hz"),
]


@pytest.mark.parametrize("value", NOT_NUMBERS, ids=repr)
@pytest.mark.parametrize("check", CHECKS, ids=["positive", "nonnegative", "finite", "range"])
def test_strings_and_bools_are_no_numbers(check, value):
    with pytest.raises(TypeError, match=r"^frequency must be a number"):
        check(value)


@pytest.mark.parametrize("value, kind", [("5", "not a string"), (np.True_, "not a bool")])
def test_the_message_says_what_the_value_is(value, kind):
    with pytest.raises(TypeError, match=kind):
        check_positive("omega", value)


@pytest.mark.parametrize("value", [5, 5.0, np.float32(5.0), np.int64(5), [1.0, 2.0],
                                   np.array([1, 2])])
def test_numbers_still_pass(value):
    assert check_positive("frequency", value) is value


@pytest.mark.parametrize("value", [1.5, 0.0, -2.0, float("nan"), float("inf"), 3, 0,
                                   np.float64(2.0), np.float64(-1.0), 1e-300, 7.0])
def test_scalar_fast_path_agrees_with_the_array_path(value):
    """The checks' fast path for plain scalars accepts and refuses exactly what the general
    path does for the same number as a one-element array (with the same message)."""
    from skfem_narrowgap import _checks as c

    checks = [lambda v: c.check_positive("x", v, "m"), lambda v: c.check_nonnegative("x", v),
              lambda v: c.check_finite("x", v),
              lambda v: c.check_in_range("x", v, 0.0, 7.0),
              lambda v: c.check_in_range("x", v, 0.0, 7.0, closed="neither")]
    for check in checks:
        outcomes = []
        for v in (value, np.array([value])):
            try:
                check(v)
                outcomes.append("ok")
            except ValueError as e:
                outcomes.append(str(e).split(", got")[0])
        assert outcomes[0] == outcomes[1]
