"""Bad inputs of the gap physics (physics/narrow_gap.py, physics/parameters.py): strings and
bools are no numbers, a complex shear wave number must be finite; one clear error each."""

import numpy as np
import pytest

from skfem_narrowgap.physics.gas import PAPER_AIR
from skfem_narrowgap.physics.narrow_gap import B, gap_coefficients, polytropic_constant
from skfem_narrowgap.physics.parameters import dimensionless_parameters


@pytest.mark.parametrize("call, name", [
    (lambda v: gap_coefficients(v, 3e-3, PAPER_AIR), "omega"),
    (lambda v: gap_coefficients(100.0, v, PAPER_AIR), "h0"),
    (lambda v: B(v), "s"),
    (lambda v: polytropic_constant(v, PAPER_AIR.sigma, PAPER_AIR.gamma), "s"),
    (lambda v: polytropic_constant(1.0, v, PAPER_AIR.gamma), "sigma"),
    (lambda v: polytropic_constant(1.0, PAPER_AIR.sigma, v), "gamma"),
    (lambda v: dimensionless_parameters(v, 3e-3, 0.49), "omega"),
])
@pytest.mark.parametrize("value", ["5", True, np.True_], ids=repr)
def test_public_functions_reject_strings_and_bools(call, name, value):
    with pytest.raises(TypeError, match=rf"^{name}\b.* must be a number"):
        call(value)


@pytest.mark.parametrize("bad", [np.nan + 1j, complex(np.inf, 0)])
def test_complex_shear_wave_number_must_be_finite(bad):
    with pytest.raises(ValueError, match="s .* must be finite"):
        polytropic_constant(bad, PAPER_AIR.sigma, PAPER_AIR.gamma)
