"""Pickling of the model objects: every object unpickles to an equal one.

"Equal" is checked numerically: the assembled matrices of the copy are exactly those of the
original (``np.array_equal``), and its results (gap force, operator matrix, coupled modes,
harmonic response) are the original's, exactly where the computation is deterministic and to
round-off where it is not (ARPACK's random start vector in the vacuum modes). Every object
makes two trips: ``pickle.loads(pickle.dumps(obj))`` and a spawned
:class:`~concurrent.futures.ProcessPoolExecutor` (the start method of Windows and macOS, and
what a Dask worker needs: the object and the task travel by pickle to a fresh interpreter).

Time dependence exp(i omega t), SI units.
"""

import copy
import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from skfem import asm

from skfem_narrowgap import (
    CoupledPanel,
    GapFE,
    Plate,
    PlateMaterial,
    PointForce,
    coupled_modes,
    rectangle_mesh,
)
from skfem_narrowgap.fe.forms import plate_bending, plate_mass

OMEGA = 2 * np.pi * 20.0  # rad/s
W = 1e-3  # m, heave of the wall
FREQS = [5.0, 10.0]  # Hz
POINTS = [[0.1], [0.1]]  # m
BCS = {"left": "clamped", "right": "clamped"}
MATERIAL = PlateMaterial.isotropic(E=70e9, nu=0.3, thickness=2e-3, density=2700)


def tilted_h0(x, y):
    """A gap width (m) varying in x, module-level so that a gap built on it pickles."""
    return 3e-3 + 2e-3 * x + 0.0 * y


# ---------------------------------------------------------------- the objects
def make_plate():
    """A 4x4 BFS plate with a point mass and a spring."""
    plate = Plate(rectangle_mesh(0.5, 0.5, 4, 4), MATERIAL)
    plate.add_point_mass((0.25, 0.25), 0.05)
    plate.add_spring((-0.25, 0.0), 2e3)
    return plate


def make_gap(h0=3e-3, **kwargs):
    return GapFE(rectangle_mesh(0.49, 0.49, 8, 8), h0=h0, open=("left", "right"), **kwargs)


def make_panel():
    return CoupledPanel(make_plate(), BCS, make_gap())


def make_stack():
    lower = Plate(rectangle_mesh(0.5, 0.5, 4, 4),
                  PlateMaterial.isotropic(E=70e9, nu=0.3, thickness=3e-3, density=2700))
    return CoupledPanel(make_plate(), BCS, make_gap(), lower=lower, lower_bcs=BCS)


def round_trip(obj):
    return pickle.loads(pickle.dumps(obj))


# ---------------------------------------------------------------- tasks for the workers
def identity(obj):
    """Back from the worker: the object pickled there and unpickled here."""
    return obj


def plate_task(plate):
    return plate.stiffness().toarray(), plate.mass().toarray(), plate.probes(POINTS).toarray()


def gap_task(gap):
    return gap.force(OMEGA, W), gap.operator().matrix(OMEGA).toarray()


def panel_task(panel):
    response = panel.harmonic_response(FREQS, PointForce((0.1, 0.1)), plate_points=POINTS
                                       if len(panel.plates) == 1 else [POINTS, None])
    return (coupled_modes(panel, 1).omega[0], panel.operator.matrix(OMEGA).toarray(),
            response.w[0])


@pytest.fixture(scope="module")
def pool():
    """One spawned worker for the whole module (start-up ~1-2 s)."""
    with ProcessPoolExecutor(max_workers=1,
                             mp_context=multiprocessing.get_context("spawn")) as executor:
        yield executor


# ---------------------------------------------------------------- comparisons
def assert_same_plate(a, b):
    for A, B in ((a.stiffness(), b.stiffness()), (a.mass(), b.mass()),
                 (a.probes(POINTS), b.probes(POINTS))):
        assert np.array_equal(A.toarray(), B.toarray())
    assert a.point_masses == b.point_masses and a.springs == b.springs
    assert type(a.element) is type(b.element)
    assert np.array_equal(a.w_dofs, b.w_dofs)
    assert np.array_equal(a.dofs_for(BCS), b.dofs_for(BCS))
    # the rebuilt basis assembles exactly what the original does
    for form in (plate_bending(a.material.D), plate_mass(a.material.mass_per_area)):
        assert np.array_equal(asm(form, a.basis).toarray(), asm(form, b.basis).toarray())


def assert_same_gap(a, b):
    for A, B in ((a.K, b.K), (a.M, b.M), (a.system_matrix(OMEGA), b.system_matrix(OMEGA))):
        assert np.array_equal(A.toarray(), B.toarray())
    assert np.array_equal(a.open_dofs, b.open_dofs)
    assert np.array_equal(a.free_dofs, b.free_dofs)
    assert np.array_equal(a.rigid_load_vectors, b.rigid_load_vectors)
    assert a.force(OMEGA, W) == b.force(OMEGA, W)
    assert np.array_equal(a.operator().matrix(OMEGA).toarray(),
                          b.operator().matrix(OMEGA).toarray())


def assert_same_panel(a, b, modes=False):
    assert np.array_equal(a.matrix(OMEGA).toarray(), b.matrix(OMEGA).toarray())
    assert np.array_equal(a.operator.derivative(OMEGA).toarray(),
                          b.operator.derivative(OMEGA).toarray())
    assert np.array_equal(a.coupling.toarray(), b.coupling.toarray())
    assert a.coefficients(OMEGA) == b.coefficients(OMEGA)
    for pa, pb in zip(a.plates, b.plates, strict=True):
        assert_same_plate(pa, pb)
    assert_same_gap(a.gap, b.gap)
    assert b.reduction_cache == {}
    if modes:
        np.testing.assert_allclose(coupled_modes(b, 1).omega, coupled_modes(a, 1).omega,
                                   rtol=1e-12)
    pts = POINTS if len(a.plates) == 1 else [POINTS, POINTS]
    ra = a.harmonic_response(FREQS, PointForce((0.1, 0.1)), plate_points=pts)
    rb = b.harmonic_response(FREQS, PointForce((0.1, 0.1)), plate_points=pts)
    for wa, wb in zip(ra.w, rb.w, strict=True):
        np.testing.assert_allclose(wb, wa, rtol=1e-13)
    np.testing.assert_allclose(rb.pressure, ra.pressure, rtol=1e-12, atol=1e-12
                               * np.abs(ra.pressure).max())


# ---------------------------------------------------------------- plain pickle
def test_plate_round_trip():
    plate = make_plate()
    clone = round_trip(plate)
    assert clone.basis is not plate.basis and clone.element is not plate.element
    assert_same_plate(plate, clone)
    # the copy still takes masses and springs
    clone.add_point_mass((0.0, 0.0), 0.1)
    assert clone.mass().sum() == pytest.approx(plate.mass().sum() + 0.1, rel=1e-12)


def test_plate_round_trip_before_first_use_of_cached_dofs():
    plate = Plate(rectangle_mesh(0.5, 0.5, 4, 4), MATERIAL)
    assert_same_plate(plate, round_trip(plate))


@pytest.mark.parametrize("solved", [False, True])
def test_uniform_gap_round_trip(solved):
    gap = make_gap(end_correction={"top": 2e-3})
    if solved:
        gap.force(OMEGA, W)  # keeps a SuperLU factorization
        gap.modes()  # and the dense acoustic modes
    clone = round_trip(gap)
    assert_same_gap(gap, clone)
    np.testing.assert_array_equal(clone.modes()[0], gap.modes()[0])
    assert np.array_equal(gap.R.toarray(), clone.R.toarray())


@pytest.mark.parametrize("model", ["viscothermal", "reynolds"])
def test_varying_gap_round_trip(model):
    gap = make_gap(tilted_h0, model=model, end_correction={"top": "veijola"})
    gap.force(OMEGA, W)
    clone = round_trip(gap)
    assert clone.h0 is tilted_h0 and not clone.uniform
    assert clone.factorable == gap.factorable
    assert_same_gap(gap, clone)


def test_varying_gap_with_a_lambda_says_why():
    gap = make_gap(lambda x, y: 3e-3 + 0.0 * x)
    with pytest.raises(pickle.PicklingError, match="module level"):
        pickle.dumps(gap)


def test_gap_with_parameters_round_trip():
    gap = make_gap()
    wide = gap.with_parameters(h0=5e-3, model="isothermal")
    assert wide.K is gap.K
    clone = round_trip(wide)  # alone: owns copies of the shared matrices
    assert clone.h0 == 5e-3 and clone.model is wide.model
    assert_same_gap(wide, clone)
    a, b = round_trip((gap, wide))  # together: still shared
    assert b.K is a.K and b.M is a.M
    assert_same_gap(gap, a)
    assert_same_gap(wide, b)


def test_operator_round_trip():
    panel = make_panel()
    op = round_trip(panel.operator)
    assert op.names == panel.operator.names
    assert np.array_equal(op.matrix(OMEGA).toarray(), panel.operator.matrix(OMEGA).toarray())
    assert np.array_equal(op.derivative(OMEGA).toarray(),
                          panel.operator.derivative(OMEGA).toarray())


@pytest.mark.parametrize("make", [make_panel, make_stack], ids=["one plate", "stack"])
def test_panel_round_trip(make):
    panel = make()
    coupled_modes(panel, 1)  # fills the reduction cache (a FastAirLoad): dropped
    panel.harmonic_response(FREQS, PointForce((0.1, 0.1)))
    assert panel.reduction_cache
    clone = round_trip(panel)
    assert clone.gap_block.gap is clone.gap  # sharing inside the object survives
    assert_same_panel(panel, clone, modes=True)


def test_varying_gap_panel_round_trip():
    panel = CoupledPanel(make_plate(), BCS, make_gap(tilted_h0))
    clone = round_trip(panel)
    assert not clone.operator.is_split
    assert_same_panel(panel, clone)  # (no eigen search: ~30 s for a varying gap)


def test_panel_with_gap_parameters_round_trip():
    panel = make_panel()
    wide = panel.with_gap_parameters(h0=5e-3)
    assert_same_panel(wide, round_trip(wide), modes=True)
    a, b = round_trip((panel, wide))  # together: still sharing plates and matrices
    assert b.plates[0] is a.plates[0] and b.gap.K is a.gap.K
    assert b.operator.terms[0].matrix is a.operator.terms[0].matrix
    assert_same_panel(panel, a)
    assert_same_panel(wide, b)


def test_copies_still_share_caches():
    """``copy.copy`` (used by ``with_parameters``) bypasses the pickled state: it shares the
    bases and caches; ``copy.deepcopy`` takes the pickle path and is equal."""
    plate = make_plate()
    assert copy.copy(plate).basis is plate.basis
    gap = make_gap()
    gap.modes()
    wide = gap.with_parameters(h0=5e-3)
    assert wide.basis is gap.basis and wide.modes()[1] is gap.modes()[1]
    panel = make_panel()
    assert panel.with_gap_parameters(h0=5e-3).reduction_cache is panel.reduction_cache
    assert_same_plate(plate, copy.deepcopy(plate))
    assert_same_gap(gap, copy.deepcopy(gap))
    assert_same_panel(panel, copy.deepcopy(panel))


# ---------------------------------------------------------------- spawned worker
def test_plate_in_spawned_process(pool):
    plate = make_plate()
    K, M, probes = pool.submit(plate_task, plate).result()
    assert np.array_equal(K, plate.stiffness().toarray())
    assert np.array_equal(M, plate.mass().toarray())
    np.testing.assert_allclose(probes, plate.probes(POINTS).toarray(), rtol=1e-14, atol=1e-16)
    assert_same_plate(plate, pool.submit(identity, plate).result())


@pytest.mark.parametrize("h0", [3e-3, tilted_h0], ids=["uniform", "varying"])
def test_gap_in_spawned_process(pool, h0):
    gap = make_gap(h0)
    force = gap.force(OMEGA, W)  # solved: a SuperLU factorization is kept
    remote_force, remote_matrix = pool.submit(gap_task, gap).result()
    assert remote_force == pytest.approx(force, rel=1e-13)
    np.testing.assert_allclose(remote_matrix, gap.operator().matrix(OMEGA).toarray(),
                               rtol=1e-14, atol=0.0)
    assert_same_gap(gap, pool.submit(identity, gap).result())


@pytest.mark.parametrize("make", [make_panel, make_stack,
                                  lambda: make_panel().with_gap_parameters(h0=5e-3)],
                         ids=["one plate", "stack", "with_gap_parameters"])
@pytest.mark.slow
def test_panel_in_spawned_process(pool, make):
    panel = make()
    remote = pool.submit(panel_task, panel)  # the worker computes while we do
    back = pool.submit(identity, panel)
    omega, T, w = panel_task(panel)
    remote_omega, remote_T, remote_w = remote.result()
    assert remote_omega == pytest.approx(omega, rel=1e-12)
    np.testing.assert_allclose(remote_T, T, rtol=1e-14, atol=0.0)
    np.testing.assert_allclose(remote_w, w, rtol=1e-12)
    assert_same_panel(panel, back.result())
