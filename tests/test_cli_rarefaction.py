"""Rarefaction through the coupled panel and the command line, against
independent routes: a panel built on a slip gap from scratch; the Reynolds slip factor
``1 + 6 Kn`` computed from the printed s and Kn. SI units, exp(i omega t).
"""

from __future__ import annotations

import re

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
from skfem_narrowgap.cli import main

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


def test_parameters_command_with_slip(capsys):
    assert main(["parameters", "--frequency", "20", "--gap-mm", "0.01",
                 "--rarefaction", "slip"]) == 0
    out = capsys.readouterr().out
    assert "rarefaction: slip" in out
    s = float(re.search(r"shear wave number s = (\S+)", out).group(1))
    kn = float(re.search(r"Knudsen = (\S+)", out).group(1))
    b = complex(re.search(r"reynolds: B = (\S+),", out).group(1))
    assert abs(b.imag - s**2 / 12 * (1 + 6 * kn)) <= 2e-3 * b.imag  # printed to 3-6 digits


def test_parameters_command_transition_is_reynolds_only(capsys):
    assert main(["parameters", "--frequency", "20", "--gap-mm", "0.01",
                 "--rarefaction", "transition"]) == 0
    out = capsys.readouterr().out
    assert "viscothermal: (the transition model applies to the Reynolds model only)" in out
    assert re.search(r"reynolds: B = \S+", out)
