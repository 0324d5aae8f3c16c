"""The block contract: a block written in a test file, with no change to any package module,
runs through the harmonic response and the complex modes, and gives what the same physics
written another way gives.

The block: the wall under the gap is a piston on a spring (mass m_p, stiffness k_p), one
unknown z (m, +z towards the plate: it closes the gap). In the symmetric operator the gap
rows hold ``-C_hat U + G P`` with ``C_hat U = int phi^P W``; the piston adds ``-z`` to the
opening W, i.e. ``+c z`` to the gap rows with ``c = int phi^P dA``, and the pressure pushes
it away from the gap, ``(k_p - omega^2 m_p) z + c^T P = 0``. The same system is a second
structure below the gap, ``CoupledPanel(plate, ..., lower=RigidBody(...))`` (sigma = -1):
two independent codings of one physics.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import scipy.sparse as sp

from skfem_narrowgap import (
    CoupledPanel,
    GapFE,
    PanelStack,
    Plate,
    PlateMaterial,
    PointForce,
    rectangle_mesh,
)
from skfem_narrowgap.coupled.blocks import BlockBase, LossFactor, check_block
from skfem_narrowgap.coupled.modes import coupled_modes
from skfem_narrowgap.coupled.reduction import JointElimination, VacuumReduction
from skfem_narrowgap.solvers.coefficients import constant, minus_omega_squared
from skfem_narrowgap.solvers.operator import Field, Term
from skfem_narrowgap.structures import RigidBody

LX, LY = 0.3, 0.2
M_P, K_P = 0.8, 4.0e3  # the piston: kg, N/m (about 11 Hz in vacuum)
SUPPORTS = {"left": "simply_supported", "right": "simply_supported",
            "bottom": "simply_supported", "top": "simply_supported"}


class SpringPiston(BlockBase):
    """The wall under the gap as a piston on a spring (module docstring)."""

    def __init__(self, gap: GapFE, mass: float, stiffness: float) -> None:
        self.gap, self.mass, self.stiffness = gap, mass, stiffness

    def fields(self, system):
        return [Field("piston", 1, np.array([0]))]

    def terms(self, system):
        n = system.n
        z = system.dofs.block("piston").start
        p = system.dofs.block(system.pressure_field(0))
        c = (self.gap.M @ np.ones(self.gap.basis.N))[self.gap.free_dofs]  # int phi dA, m^2
        rows = np.concatenate([np.full(c.size, z), np.arange(p.start, p.stop)])
        cols = np.concatenate([np.arange(p.start, p.stop), np.full(c.size, z)])
        C = sp.csr_matrix((np.concatenate([c, c]), (rows, cols)), shape=(n, n))

        def one(value):
            return sp.csr_matrix(([value], ([z], [z])), shape=(n, n))

        return [Term("piston C", C, constant(1.0)), Term("piston K", one(self.stiffness),
                                                          constant(1.0)),
                Term("piston M", one(self.mass), minus_omega_squared)]

    def lowest_frequency(self, system):
        return np.sqrt(self.stiffness / self.mass)  # the piston on its spring, rad/s


@pytest.fixture(scope="module")
def systems():
    mesh = rectangle_mesh(LX, LY, 6, 4)
    material = PlateMaterial.isotropic(E=70e9, nu=0.3, thickness=1.5e-3, density=2700.0)
    gap = GapFE(mesh, h0=4e-3, open=("perimeter",))
    with_block = CoupledPanel(Plate(mesh, material), SUPPORTS, gap,
                              blocks=[SpringPiston(gap, M_P, K_P)])
    two_structures = CoupledPanel(Plate(mesh, material), SUPPORTS, gap,
                                  lower=RigidBody(mesh, M_P, K_P))
    return with_block, two_structures


def test_a_block_in_a_test_file_adds_unknowns_and_terms(systems):
    with_block, _ = systems
    assert with_block.dofs.names == ["plate 0", "pressure", "piston"]
    assert {"piston C", "piston K", "piston M"} <= set(with_block.operator.names)
    with pytest.raises(TypeError, match="lacks fields, terms"):
        check_block(object())


def test_block_receptance_equals_the_second_structure(systems):
    with_block, two = systems
    f = np.linspace(5.0, 60.0, 20)
    load, pts = PointForce((0.1, 0.05)), [(0.1, 0.05), (-0.12, 0.02)]
    a = with_block.harmonic_response(f, load, plate_points=pts, method="direct")
    b = two.harmonic_response(f, load, plate_points=[pts, None], method="direct")
    np.testing.assert_allclose(a.transfer(), b.transfer(), rtol=1e-10, atol=0)
    # the piston moves: the air couples it (its receptance is not the plate's without it)
    alone = CoupledPanel(with_block.plates[0], SUPPORTS, with_block.gap).harmonic_response(
        f, load, plate_points=pts, method="direct")
    assert np.max(np.abs(alone.transfer() / a.transfer() - 1)) > 1e-2


@pytest.mark.slow
def test_block_complex_modes_equal_the_second_structure(systems):
    with_block, two = systems
    a, b = coupled_modes(with_block, 3), coupled_modes(two, 3)
    np.testing.assert_allclose(a.omega, b.omega, rtol=1e-10)
    assert np.all(a.residual < 1e-10)


def test_joint_elimination_equals_the_gap_reduction(systems):
    """The generic elimination (one sparse LU of all the blocks' unknowns) against the gap's
    own fast modal air load, on a panel without the piston."""
    _, two = systems
    panel = CoupledPanel(two.plates[0], SUPPORTS, two.gap)
    red = VacuumReduction(panel, 10)
    joint = JointElimination(panel, red.phi)
    v = np.linspace(1.0, 2.0, red.m)
    for om in (2 * np.pi * 7.0, 2 * np.pi * (30.0 + 4.0j)):
        Tr, ref = red(om), joint(om)
        assert np.linalg.norm(Tr - ref) <= 1e-9 * np.linalg.norm(ref)
        x = red.start_vector(om, v)
        y = np.concatenate([red.phi @ v, joint.start(om, v)])
        np.testing.assert_allclose(x, y / np.linalg.norm(y), rtol=0, atol=1e-9)


@pytest.mark.slow
def test_a_block_resonance_below_the_structures_is_found(systems):
    """A piston tuned far below the plate (0.5 Hz): it says so (``lowest_frequency``), and the
    search finds its mode as the second structure's does."""
    with_block, two = systems
    plate, gap = with_block.plates[0], with_block.gap
    soft = CoupledPanel(plate, SUPPORTS, gap, blocks=[SpringPiston(gap, M_P, 8.0)])
    ref = CoupledPanel(plate, SUPPORTS, gap, lower=RigidBody(gap.mesh, M_P, 8.0))
    a, b = coupled_modes(soft, 2), coupled_modes(ref, 2)
    assert abs(a.omega[0]) < 2 * np.pi * 1.0  # the piston's mode, below 1 Hz
    np.testing.assert_allclose(a.omega, b.omega, rtol=1e-10)


def test_loss_factor_block_is_the_loss_factor(systems):
    """``blocks=[LossFactor(eta)]`` is a stack's ``loss_factor=eta``: the same operator and
    the same ``loss_factor`` for the force outputs; two of them are refused."""
    with_block, _ = systems
    plate, gap = with_block.plates[0], with_block.gap
    a = CoupledPanel(plate, SUPPORTS, gap, blocks=[LossFactor(0.1)])
    b = PanelStack([plate], SUPPORTS, [gap], loss_factor=0.1)
    assert a.loss_factor == b.loss_factor == 0.1
    om = 2 * np.pi * 20.0
    assert abs(a.matrix(om) - b.matrix(om)).max() <= 1e-14 * abs(b.matrix(om)).max()
    K = a.operator.term("K").matrix
    assert abs(a.matrix(om) - CoupledPanel(plate, SUPPORTS, gap).matrix(om) - 0.1j * K).max() \
        <= 1e-12 * abs(K).max()
    with pytest.raises(ValueError, match="one structural loss factor"):
        PanelStack([plate], SUPPORTS, [gap], loss_factor=0.1, blocks=[LossFactor(0.2)])
    with pytest.raises(ValueError, match=r"LossFactor.eta must be a number in \[0, 1\)"):
        LossFactor(1.5)


class Unsymmetric(BlockBase):
    def terms(self, system):
        A = sp.csr_matrix(([1.0], ([0], [1])), shape=(system.n, system.n))
        return [Term("bad", A, constant(1.0))]


def test_an_unsymmetric_block_term_is_refused(systems):
    with_block, _ = systems
    with pytest.raises(ValueError, match="term 'bad' of Unsymmetric is not symmetric"):
        CoupledPanel(with_block.plates[0], SUPPORTS, with_block.gap, blocks=[Unsymmetric()])


def test_a_system_with_a_block_pickles_and_changes_gap(systems):
    """A system with a user's block travels to a worker (pickle) and takes another gap width
    (rebuilt: the block may depend on the gap), as a fresh build does."""
    with_block, _ = systems
    f, load, pts = [12.0, 31.0], PointForce((0.1, 0.05)), [(0.1, 0.05)]
    ref = with_block.harmonic_response(f, load, plate_points=pts, method="direct").transfer()
    copy = pickle.loads(pickle.dumps(with_block))
    got = copy.harmonic_response(f, load, plate_points=pts, method="direct").transfer()
    np.testing.assert_array_equal(got, ref)
    wider = with_block.with_gap_parameters(h0=6e-3)
    gap6 = with_block.gap.with_parameters(h0=6e-3)
    fresh = CoupledPanel(with_block.plates[0], SUPPORTS, gap6,
                         blocks=[SpringPiston(gap6, M_P, K_P)])
    np.testing.assert_allclose(
        wider.harmonic_response(f, load, plate_points=pts, method="direct").transfer(),
        fresh.harmonic_response(f, load, plate_points=pts, method="direct").transfer(),
        rtol=1e-12)
