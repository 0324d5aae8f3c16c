"""The flexible panel of the test fixtures (``tests/paper_panels.py``, built from the public
API) is the panel of the paper layer (:mod:`skfem_narrowgap.paper.flexible_panel`): the same
material, supports and mass, and the same matrices, gap and operator, exactly.

The core layers' tests build the paper's panel through the fixtures ``paper_panel``,
``panel_material``, ``panel_supports`` and ``panel_mass`` (``tests/conftest.py``); this test
keeps them the panel the paper layer reproduces.
"""

from __future__ import annotations

import numpy as np
import pytest

from skfem_narrowgap import air
from skfem_narrowgap.paper import flexible_panel


def test_material_supports_and_mass(panel_material, panel_supports, panel_mass):
    paper = flexible_panel.panel_material()
    np.testing.assert_array_equal(panel_material.D, paper.D)
    assert panel_material.mass_per_area == paper.mass_per_area
    assert panel_material.thickness == paper.thickness
    assert panel_supports == flexible_panel.PANEL_BCS
    assert panel_mass == flexible_panel.panel_mass()


def assert_same_sparse(a, b):
    assert a.shape == b.shape and (a != b).nnz == 0


@pytest.mark.parametrize("args, kwargs", [
    ((10e-3, 4), {}),
    ((3e-3, 6), {"model": "reynolds"}),
    ((5e-3, 4), {"model": "inviscid", "gap_elements": 6}),
    ((10e-3, 2), {"gas": air(pressure=3000.0)}),
    ((10e-3,), {}),
], ids=["10mm-4", "3mm-6-reynolds", "5mm-4-gap6-inviscid", "10mm-2-3kPa", "10mm-16"])
def test_the_panel_is_the_paper_layers(paper_panel, args, kwargs):
    ours, paper = paper_panel(*args, **kwargs), flexible_panel.panel_system(*args, **kwargs)
    assert len(ours.plates) == len(paper.plates) == 1
    for k in range(len(paper.plates)):
        assert_same_sparse(ours.stiffness_matrices[k], paper.stiffness_matrices[k])
        assert_same_sparse(ours.mass_matrices[k], paper.mass_matrices[k])
        np.testing.assert_array_equal(ours.fixed[k], paper.fixed[k])
        np.testing.assert_array_equal(ours.plates[k].mesh.p, paper.plates[k].mesh.p)
        assert type(ours.plates[k].element) is type(paper.plates[k].element)
    g, h = ours.gap, paper.gap
    assert g.h0 == h.h0 and g.model == h.model and g.gas == h.gas
    assert g.rarefaction == h.rarefaction
    np.testing.assert_array_equal(g.mesh.p, h.mesh.p)
    np.testing.assert_array_equal(g.mesh.t, h.mesh.t)
    np.testing.assert_array_equal(g.open_dofs, h.open_dofs)
    assert ours.fingerprint == paper.fingerprint
    for omega in (2 * np.pi * 9.0, 2 * np.pi * (20.0 + 3.0j)):
        assert_same_sparse(g.system_matrix(omega), h.system_matrix(omega))
        assert_same_sparse(ours.matrix(omega), paper.matrix(omega))
