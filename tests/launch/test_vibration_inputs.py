"""Random vibration of panels the model cannot answer as asked (launch/vibration.py): an
undamped panel in vacuum is refused with the frequency of its undamped resonance and how to
add damping (numpy's LinAlgError before); a gap outside the model's range warns once per
call, at the user's line (once per batch of frequencies, inside the package, before)."""

import warnings

import pytest
from test_vibration import spring_panel

from skfem_narrowgap import ModelValidityWarning, Plate, PlateMaterial, rectangle_mesh
from skfem_narrowgap.coupled.stack import HoldDowns, PanelStack
from skfem_narrowgap.launch.sampling import UnboundedResponseError
from skfem_narrowgap.launch.spectra import GEVS_COMPONENT_QUALIFICATION as GEVS
from skfem_narrowgap.launch.vibration import random_vibration

LX, LY = 0.3, 0.2


def test_an_undamped_panel_says_how_to_add_damping():
    mesh = rectangle_mesh(LX, LY, 2, 2)
    plate = Plate(mesh, PlateMaterial.isotropic(70e9, 0.3, 2e-3, 2700.0))
    corners = [(-LX, -LY), (LX, -LY), (LX, LY), (-LX, LY)]
    stack = PanelStack([plate], None, None, hold_downs=HoldDowns(corners), loss_factor=0.0)
    with pytest.raises(UnboundedResponseError, match=r"the response of the PanelStack is "
                                                     r"unbounded near f = .* Hz: an undamped "
                                                     r"resonance \(loss_factor = 0, no gap\)"
                                                     r".*PanelStack\(\.\.\., "
                                                     r"loss_factor=0.01\)") as info:
        random_vibration(stack, GEVS, points=[(0.0, 0.0)], tol=1e-2)
    assert 20.0 < info.value.frequency_hz < 2000.0


def test_one_validity_warning_per_call_at_the_users_line():
    panel = spring_panel(0.05, n=4)  # 50 mm: k = omega h0 / c0 = 1.8 at 2 kHz
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        random_vibration(panel, GEVS, points=[(0.0, 0.0)], tol=1e-2)
    validity = [w for w in caught if issubclass(w.category, ModelValidityWarning)]
    assert len(validity) == 1, [str(w.message) for w in validity]
    assert validity[0].filename == __file__
    assert "reduced frequency k = omega h0 / c0 = 1.8" in str(validity[0].message)
    assert "f = 2000 Hz" in str(validity[0].message)
