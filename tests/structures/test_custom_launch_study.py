"""The launch layer and the studies on a structure of the contract that is not a Plate: a
membrane written in scikit-fem (SkfemStructure) under a normal-incidence sound field, and a
parameter study over its gap width; each against an independent computation."""

from __future__ import annotations

import numpy as np
import pytest
from skfem import Basis, BilinearForm, ElementTriP1, MeshTri
from skfem.helpers import dot, grad

from skfem_narrowgap import CoupledPanel, GapFE, Modes, Study, coupled_modes, grid
from skfem_narrowgap.coupled.loads import OuterPressure
from skfem_narrowgap.launch.acoustic_noise import acoustic_response
from skfem_narrowgap.launch.bands import BandSpectrum
from skfem_narrowgap.structures import SkfemStructure

A, T, MU = 0.15, 3000.0, 0.35  # radius (m), tension (N/m), mass per area (kg/m^2)


def membrane_panel(h0: float = 2e-3) -> CoupledPanel:
    mesh = MeshTri.init_circle(3).scaled(A)
    mesh = mesh.with_boundaries({"rim": mesh.boundary_facets()})
    basis = Basis(mesh, ElementTriP1())
    drum = SkfemStructure(basis, BilinearForm(lambda u, v, w: T * dot(grad(u), grad(v))),
                          BilinearForm(lambda u, v, w: MU * u * v), name="membrane")
    return CoupledPanel(drum, {"rim": "w"}, GapFE(mesh, h0=h0, open=("rim",)))


def build(params):  # module level: a study's build function
    return membrane_panel(params["h0_m"])


@pytest.mark.slow
def test_normal_incidence_noise_on_a_membrane():
    """Normal incidence is a uniform pressure on the face: the RMS of w at the centre from
    ``acoustic_response`` equals the integral of |H|^2 S_p over the band, H the transfer
    function of a unit OuterPressure computed directly, on a fine grid (trapezoid)."""
    panel = membrane_panel()
    spl = BandSpectrum([100.0, 125.0, 160.0, 200.0], [120.0, 120.0, 120.0, 120.0])
    band = (95.0, 215.0)
    r = acoustic_response(panel, spl, points=[(0.0, 0.0)], field="normal", band=band,
                          tol=1e-4)
    f = np.linspace(*band, 6001)
    H = panel.harmonic_response(f, OuterPressure(1.0), plate_points=[(0.0, 0.0)],
                                method="direct", fields=False).transfer()[:, 0]
    ref = np.sqrt(np.trapezoid(np.abs(H) ** 2 * spl.psd(f), f))
    assert r.rms["w 0"][0] == pytest.approx(ref, rel=2e-3)


def test_a_study_over_the_gap_of_a_membrane(tmp_path):
    """A Study whose build function returns the membrane panel: its rows are the modes of the
    panels built directly."""
    result = Study(build, grid(h0_m=[1.5e-3, 3e-3]), Modes(1)).run(tmp_path / "study")
    table = result.table
    for h0 in (1.5e-3, 3e-3):
        row = table.where(h0_m=h0, mode=0)
        direct = coupled_modes(membrane_panel(h0), 1)
        assert len(row) == 1
        assert row.column("frequency_hz")[0] == pytest.approx(direct.frequency_hz[0], rel=1e-9)
        assert row.column("damping_ratio")[0] == pytest.approx(direct.damping_ratio[0], rel=1e-7)
