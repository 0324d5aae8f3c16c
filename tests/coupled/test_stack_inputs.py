"""Bad hold-downs of a stack (coupled/stack.py): two rigid hold-downs at one point, or at
two points held at one mesh vertex, would each report the whole reaction (the stack's
hold-down force doubled); both are refused naming the points. Springs at one vertex act in
parallel and are kept."""

import pytest

from skfem_narrowgap import Plate, PlateMaterial, rectangle_mesh
from skfem_narrowgap.coupled.stack import HoldDowns, PanelStack

LX, LY = 0.3, 0.2


@pytest.fixture(scope="module")
def plates():
    mesh = rectangle_mesh(LX, LY, 4, 4)
    return [Plate(mesh, PlateMaterial.isotropic(70e9, 0.3, 2e-3, 2700.0)) for _ in range(2)]


def test_one_rigid_hold_down_per_point():
    with pytest.raises(ValueError, match=r"HoldDowns.points\[1\] and HoldDowns.points\[2\] "
                                         r"are the same point \(0.1, 0\) m: give each "
                                         r"hold-down once"):
        HoldDowns([(0.0, 0.0), (0.1, 0.0), (0.1, 0.0)])
    HoldDowns([(0.1, 0.0), (0.1, 0.0)], stiffness=1e6)  # two springs in parallel


def test_one_rigid_hold_down_per_vertex(plates):
    with pytest.raises(ValueError, match=r"HoldDowns.points\[0\] = \(0, 0\) m and "
                                         r"HoldDowns.points\[1\] = \(0.01, 0.01\) m are held "
                                         r"at the same vertex of plates\[0\].*counting it "
                                         r"twice"):
        PanelStack(plates, None, None, hold_downs=HoldDowns([(0.0, 0.0), (0.01, 0.01)]))
    stack = PanelStack(plates, None, None,
                       hold_downs=HoldDowns([(0.0, 0.0), (0.01, 0.01)], stiffness=1e6),
                       loss_factor=0.01)
    assert len(stack.hold_down_dofs[0]) == 2
