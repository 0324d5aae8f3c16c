"""A rigid body on springs as a structure (structures.rigid.RigidBody) against the rigid-shape
loads of the finite element gap (fe.gap.rigid_wall.RigidGapFE) and the rigid-panel dynamics of
reference.rigid: two other codings of the same physics."""

from __future__ import annotations

import numpy as np
import pytest

from skfem_narrowgap import (
    CoupledPanel,
    GapFE,
    PointForce,
    RigidGapFE,
    RigidPanel,
    coupled_modes,
    rectangle_mesh,
)
from skfem_narrowgap.structures import RigidBody

LX, LY = 0.06, 0.04          # half-lengths, m
MASS, K = 0.05, 2.0e3        # kg, N/m
INERTIA = (2e-5, 1e-5)       # kg m^2 for alpha (w = alpha x) and beta (w = beta y)
K_ROT = (4.0, 1.5)           # N m/rad


@pytest.fixture(scope="module")
def gap():
    return GapFE(rectangle_mesh(LX, LY, 12, 8), h0=0.4e-3, open=("perimeter",))


def test_heave_tilt_receptance_equals_the_rigid_gap_loads(gap):
    """w at a point from a force at another: ``[1, x, y] (K - omega^2 M - Z)^-1 [1, x_f,
    y_f]^T`` with Z the gap's 3 x 3 rigid load matrix."""
    body = RigidBody(gap.mesh, MASS, K, inertia=INERTIA, rotational_stiffness=K_ROT)
    panel = CoupledPanel(body, None, gap)
    f = np.linspace(10.0, 200.0, 12)
    xf, xp = (0.02, -0.01), (-0.03, 0.015)
    h = panel.harmonic_response(f, PointForce(xf), plate_points=[xp], method="direct")
    rigid = RigidGapFE(gap)
    Ks, Ms = np.diag([K, *K_ROT]), np.diag([MASS, *INERTIA])
    for fk, hk in zip(f, h.transfer()[:, 0], strict=True):
        om = 2 * np.pi * fk
        H = np.linalg.inv(Ks - om**2 * Ms - rigid.load_matrix(om))
        ref = np.array([1.0, *xp]) @ H @ np.array([1.0, *xf])
        assert abs(hk - ref) <= 1e-10 * abs(ref)


@pytest.mark.slow
def test_heave_mode_equals_the_rigid_panel_eigenvalue(gap):
    """The complex heave mode of one DOF on a spring (the structure's vacuum modes: all of
    them, dense) against RigidPanel's complex eigenvalue of k - omega^2 m - Z(omega)."""
    body = RigidBody(gap.mesh, MASS, K)
    modes = coupled_modes(CoupledPanel(body, None, gap), 1)
    ref = RigidPanel(MASS, K, RigidGapFE(gap).heave_load).response()
    assert modes.omega[0] == pytest.approx(ref.omega_eig, rel=1e-9)
    assert modes.damping_ratio[0] == pytest.approx(ref.xi_eig, rel=1e-8)


def test_three_dof_body_has_its_three_modes(gap):
    body = RigidBody(gap.mesh, MASS, K, inertia=INERTIA, rotational_stiffness=K_ROT)
    modes = coupled_modes(CoupledPanel(body, None, gap), 3)
    om = modes.omega
    rigid = RigidGapFE(gap)
    Ks, Ms = np.diag([K, *K_ROT]), np.diag([MASS, *INERTIA])
    for w in om:  # each a root of det(K - omega^2 M - Z(omega)) = 0
        s = np.linalg.svd(Ks - w**2 * Ms - rigid.load_matrix(w), compute_uv=False)
        assert s[-1] <= 1e-8 * s[0]


def test_bad_input():
    mesh = rectangle_mesh(LX, LY, 2, 2)
    with pytest.raises(ValueError, match="mass must be > 0"):
        RigidBody(mesh, -1.0, K)
    with pytest.raises(ValueError, match="stiffness must be a finite number >= 0"):
        RigidBody(mesh, MASS, float("nan"))
    with pytest.raises(TypeError, match="face_mesh must be a linear MeshTri or MeshQuad"):
        RigidBody("mesh", MASS, K)
    with pytest.raises(ValueError, match="no boundaries or points to support"):
        RigidBody(mesh, MASS, K).dofs_for({"left": "clamped"})


@pytest.mark.slow
def test_target_and_vacuum_modes_of_a_one_dof_body(gap):
    """A body of one DOF: its vacuum mode (dense: every mode) and a mode near a target."""
    from skfem_narrowgap import vacuum_modes

    body = RigidBody(gap.mesh, MASS, K)
    f, phi = vacuum_modes(body, None, 1)
    assert f[0] == pytest.approx(np.sqrt(K / MASS) / (2 * np.pi), rel=1e-12)
    assert phi[0, 0] ** 2 * MASS == pytest.approx(1.0, rel=1e-12)
    ref = RigidPanel(MASS, K, RigidGapFE(gap).heave_load).response()
    near = coupled_modes(CoupledPanel(body, None, gap), 1, target_hz=abs(ref.omega_eig) / 6.0)
    assert near.omega[0] == pytest.approx(ref.omega_eig, rel=1e-9)
