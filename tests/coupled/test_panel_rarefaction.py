"""Rarefaction through the coupled panel (coupled/panel.py: with_gap_parameters), against an
independent route: a panel built on a slip gap from scratch. SI units, exp(i omega t).
"""

from __future__ import annotations

import numpy as np
import pytest

from skfem_narrowgap import (
    CoupledPanel,
    GapFE,
    Plate,
    PlateMaterial,
    PointForce,
    air,
    rectangle_mesh,
)

MATERIAL = PlateMaterial.isotropic(E=70e9, nu=0.3, thickness=1e-3, density=2700.0)
BCS = {"left": "clamped", "right": "clamped"}
GAS = air(pressure=300.0)  # Pa: Kn about 0.07 at h0 = 0.3 mm


@pytest.mark.filterwarnings("ignore::skfem_narrowgap.ModelValidityWarning")  # Kn 0.07, meant
def test_with_gap_parameters_rarefaction_equals_a_panel_built_on_a_slip_gap():
    mesh = rectangle_mesh(0.2, 0.15, 6, 6)
    plate = Plate(mesh, MATERIAL)
    base = CoupledPanel(plate, BCS, GapFE(mesh, h0=0.3e-3, gas=GAS, open=("perimeter",)))
    fresh = CoupledPanel(plate, BCS, GapFE(mesh, h0=0.3e-3, gas=GAS, open=("perimeter",),
                                           rarefaction="slip"))
    copy = base.with_gap_parameters(rarefaction="slip")
    f = [20.0, 60.0, 150.0]  # Hz
    load = PointForce((0.05, 0.03))
    h_copy = copy.harmonic_response(f, load, plate_points=[(0.05, 0.03)], method="direct")
    h_fresh = fresh.harmonic_response(f, load, plate_points=[(0.05, 0.03)], method="direct")
    h_base = base.harmonic_response(f, load, plate_points=[(0.05, 0.03)], method="direct")
    np.testing.assert_allclose(h_copy.transfer(), h_fresh.transfer(), rtol=1e-12)
    assert np.max(np.abs(h_copy.transfer() - h_base.transfer())) > 1e-3 * np.max(
        np.abs(h_base.transfer()))  # slip matters here
    back = copy.with_gap_parameters(rarefaction=None)
    np.testing.assert_allclose(back.harmonic_response(f, load, plate_points=[(0.05, 0.03)],
                                                      method="direct").transfer(),
                               h_base.transfer(), rtol=1e-12)
