"""Every structure of the contract travels to a process-pool or Dask worker (pickle) and
computes there exactly what it computes here; scikit-fem's global elements (Morley, ...)
hold lambdas and are made anew on unpickling."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from skfem import Basis, BilinearForm, ElementHex1, ElementTriMorley, MeshHex, MeshTri
from skfem.helpers import dd, ddot

from skfem_narrowgap import CoupledPanel, GapFE, PointForce, rectangle_mesh
from skfem_narrowgap.structures import RigidBody, SkfemStructure, SolidFace

L = 0.2  # half-length of the square, m


def morley():
    mesh = MeshTri.init_tensor(np.linspace(-L, L, 7), np.linspace(-L, L, 7)).with_boundaries(
        {"perimeter": lambda x: np.isclose(np.abs(x[0]), L) | np.isclose(np.abs(x[1]), L)})
    D, mu = 50.0, 2.7  # N m, kg/m^2
    K = BilinearForm(lambda u, v, w: D * ddot(dd(u), dd(v)))
    M = BilinearForm(lambda u, v, w: mu * u * v)
    return SkfemStructure(Basis(mesh, ElementTriMorley()), K, M, name="plate by hand"), \
        mesh, {"perimeter": "w"}


def rigid():
    mesh = rectangle_mesh(L, L, 6, 6)
    return RigidBody(mesh, 0.3, 2e3, inertia=(1e-3, 1e-3), rotational_stiffness=(5.0, 5.0)), \
        mesh, None


def solid():
    axes = (np.linspace(-L, L, 5), np.linspace(-L, L, 5), np.array([0.0, 0.01]))
    at = lambda i, v: (lambda x: np.isclose(x[i], v))  # noqa: E731
    mesh = MeshHex.init_tensor(*axes).with_boundaries(
        {"left": at(0, -L), "right": at(0, L), "front": at(1, -L), "back": at(1, L),
         "bottom": at(2, 0.0)})
    s = SolidFace(mesh, 70e9, 0.3, 2700.0, face="bottom", element=ElementHex1())
    return s, s.face.mesh, {"left": "clamped", "right": "clamped"}


@pytest.mark.parametrize("build", [morley, rigid, solid], ids=["morley", "rigid", "solid"])
def test_structure_pickles_with_its_panel(build):
    structure, mesh, supports = build()
    panel = CoupledPanel(structure, supports, GapFE(mesh, h0=3e-3, open=("perimeter",)))
    copy = pickle.loads(pickle.dumps(panel))
    assert copy.fingerprint == panel.fingerprint
    f, load, pts = [15.0, 40.0], PointForce((0.05, 0.02)), [(-0.07, 0.03)]
    a = panel.harmonic_response(f, load, plate_points=pts, method="direct").transfer()
    b = copy.harmonic_response(f, load, plate_points=pts, method="direct").transfer()
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(copy.plates[0].rigid_translation(),
                                  structure.rigid_translation())
