"""A rigid panel's gap load that is not a finite number (reference/rigid.py) is refused
naming the frequency, before scipy's root finders see it ("function value at x=0.063 is
NaN" before)."""

import math

import pytest

from skfem_narrowgap import RigidPanel


@pytest.mark.parametrize("method", ["response", "phase_resonance", "eigenfrequency"])
def test_a_nan_gap_load_names_the_frequency(method):
    panel = RigidPanel(2.5, 9000.0, lambda omega: complex(math.nan, 0.0))
    with pytest.raises(ValueError, match=r"gap_load\(omega\) returned \(?nan\+0j\)? at "
                                         r"omega = .* rad/s \(f = .* Hz\): the gap load must "
                                         r"be a finite number"):
        getattr(panel, method)()


def test_a_gap_load_that_is_no_number():
    with pytest.raises(TypeError, match=r"gap_load\(omega\) must return a number .*got str "
                                        r"'5'"):
        RigidPanel(2.5, 9000.0, lambda omega: "5").added_mass(10.0)
    panel = RigidPanel(2.5, 9000.0, lambda omega: 0.5 * omega**2 + 0j)  # 0.5 kg of air
    assert panel.added_mass(10.0) == pytest.approx(0.5)
