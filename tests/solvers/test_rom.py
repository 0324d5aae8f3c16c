"""The reduced-order frequency sweep (solvers/rom.py) against direct solves.

References: direct sparse solves of the same operator (scipy's spsolve on the assembled
matrix, independent of the package's LU), exact Taylor coefficients of known functions, and
a deliberately coarse reduced model whose error must be overestimated, never hidden.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from skfem_narrowgap.coupled import response
from skfem_narrowgap.coupled.loads import BaseMotion, OuterPressure, PointForce
from skfem_narrowgap.solvers.reduced_basis import ReducedBasis, taylor_coefficients
from skfem_narrowgap.solvers.reduced_model import ReducedModel
from skfem_narrowgap.solvers.rom import reduced_sweep

OMEGA = 2 * np.pi * np.linspace(1.0, 40.0, 60)


@pytest.fixture(scope="module")
def panel(paper_panel):
    return paper_panel(10e-3, 8)


def _problem(panel, load, xy=(0.31, 0.17)):
    loads = response.load_list(load, 1)
    outputs, _ = response.probe_outputs(panel, [[xy[0]], [xy[1]]], None)
    return response.split_rhs(panel, loads), outputs


def _refined(T, b):
    """A direct solve with three steps of iterative refinement: scipy's spsolve of the
    diagonally scaled matrix (unscaled, its residual is ~1e-6 relative here)."""
    d = 1.0 / np.sqrt(np.abs(T.diagonal()))
    Ts = (sp.diags(d) @ T @ sp.diags(d)).tocsc()
    y = spsolve(Ts, d * b)
    for _ in range(3):
        y = y + spsolve(Ts, d * b - Ts @ y)
    return d * y


def _direct(panel, rhs, L):
    return np.array([(L @ _refined(panel.operator.matrix(w), rhs(w)))[0] for w in OMEGA])


def test_taylor_coefficients_are_exact():
    # 1/(omega^2) about sigma = 2, radius 1: c_j = (j + 1) (-1)^j / 2^(j + 2)
    c = taylor_coefficients(lambda w: 1.0 / w**2, 2.0, 1.0, 6)
    j = np.arange(7)
    assert np.allclose(c, (j + 1) * (-1.0) ** j / 2.0 ** (j + 2), rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("load", [PointForce((0.31, 0.17)), BaseMotion()],
                         ids=["point force", "base motion"])
def test_reduced_sweep_equals_direct_solves(panel, load):
    rhs, outputs = _problem(panel, load)
    r = reduced_sweep(panel.operator, OMEGA, rhs, outputs=outputs, tol=1e-8)
    ref = _direct(panel, rhs, outputs["w 0"])
    err = np.abs(r.outputs["w 0"][:, 0] - ref) / np.abs(ref)
    assert err.max() < 1e-8
    assert np.all(r.error_estimate <= 1e-8)
    assert r.factorizations < 10 and r.direct.size == 0  # far fewer than 60 frequencies


def test_outputs_alone_are_within_the_tolerance(panel):
    """Without the states, a frequency converged at a pass keeps its solution while the
    basis grows for the others (rom_estimate.re_estimate): the outputs are still within the
    tolerance of direct solves, as is every estimate."""
    rhs, outputs = _problem(panel, PointForce((0.31, 0.17)))
    r = reduced_sweep(panel.operator, OMEGA, rhs, outputs=outputs, tol=1e-8,
                      keep_states=False)
    ref = _direct(panel, rhs, outputs["w 0"])
    assert r.states is None and r.direct.size == 0
    assert np.max(np.abs(r.outputs["w 0"][:, 0] - ref) / np.abs(ref)) < 1e-8
    assert np.all(r.error_estimate <= 1e-8)


def test_states_without_outputs_are_within_the_tolerance(panel):
    """Without outputs the tolerance is on the state, and converged frequencies keep their
    solutions: each state within the tolerance of a refined direct solve."""
    rhs, _ = _problem(panel, PointForce((0.31, 0.17)))
    r = reduced_sweep(panel.operator, OMEGA[::3], rhs, tol=1e-7)
    for x, w in zip(r.states, OMEGA[::3], strict=True):
        ref = _refined(panel.operator.matrix(w), rhs(w))
        assert np.linalg.norm(x - ref) <= 1e-7 * np.linalg.norm(ref)


def test_reduced_matrices_of_a_grown_basis(panel):
    """The reduced matrices extended by the new rows and columns when the basis grows equal
    V^T A_k V formed from the whole basis."""
    rhs, _ = _problem(panel, PointForce((0.31, 0.17)))
    d = 1.0 / np.sqrt(np.abs(panel.operator.matrix(OMEGA[20]).diagonal()))
    basis = ReducedBasis(panel.operator, rhs, d)
    basis.add_point(OMEGA[10], 0.2 * OMEGA[10], moments=3)
    basis.reduced()
    basis.add_point(OMEGA[40], 0.2 * OMEGA[40], moments=3)
    Ar, _ = basis.reduced()
    V = basis.V
    for A_k, A_r in zip(basis.A, Ar, strict=True):
        ref = V.T @ (A_k @ V)
        assert np.abs(A_r - ref).max() <= 1e-13 * np.abs(ref).max()


def test_states_are_the_solutions(panel):
    rhs, outputs = _problem(panel, PointForce((0.31, 0.17)))
    r = reduced_sweep(panel.operator, OMEGA[::10], rhs, outputs=outputs)
    for x, w in zip(r.states, OMEGA[::10], strict=True):
        ref = _refined(panel.operator.matrix(w), rhs(w))
        assert np.linalg.norm(x - ref) <= 1e-7 * np.linalg.norm(ref)


def test_a_coarse_model_overestimates_its_error(panel):
    """One expansion point with two moments: the outputs are wrong by up to tens of percent,
    and the estimate must say so at every frequency where the error is above round-off."""
    rhs, outputs = _problem(panel, PointForce((0.31, 0.17)), xy=(0.0, 0.0))
    L = outputs["w 0"]
    d = 1.0 / np.sqrt(np.abs(panel.operator.matrix(OMEGA[20]).diagonal()))
    basis = ReducedBasis(panel.operator, rhs, d, (L @ sp.diags(d)).toarray().T)
    basis.add_point(OMEGA[20], 0.4 * OMEGA[20], moments=2)
    from skfem_narrowgap.solvers.rom_estimate import estimate

    Z, est = estimate(basis, OMEGA)
    y = (L @ (d[:, None] * (basis.V @ Z)))[0]
    ref = _direct(panel, rhs, L)
    err = np.abs(y - ref) / np.abs(y)
    big = err > 1e-9
    assert big.sum() > 40
    assert np.all(est[big] >= err[big])


def test_tolerance_left_above_is_solved_directly(panel):
    """With one expansion point allowed, the frequencies the model cannot certify are solved
    directly and marked."""
    rhs, outputs = _problem(panel, PointForce((0.31, 0.17)))
    r = reduced_sweep(panel.operator, OMEGA, rhs, outputs=outputs, max_points=1, moments=2)
    assert r.direct.size > 0 and r.factorizations == 1 + r.direct.size
    ref = _direct(panel, rhs, outputs["w 0"])
    err = np.abs(r.outputs["w 0"][:, 0] - ref) / np.abs(ref)
    assert err.max() < 1e-8


@pytest.mark.parametrize("kwargs, match", [
    ({"tol": 0.0}, "tol must lie in"),
    ({"tol": 0.5}, "tol must lie in"),
    ({"omega": [-1.0, 2.0]}, "omega must be a non-empty 1-D array"),
    ({"omega": []}, "omega must be a non-empty 1-D array"),
], ids=["tol-zero", "tol-large", "omega-negative", "omega-empty"])
def test_bad_arguments(panel, kwargs, match):
    rhs, outputs = _problem(panel, PointForce((0.31, 0.17)))
    args = {"omega": OMEGA, **kwargs}
    omega = args.pop("omega")
    with pytest.raises(ValueError, match=match):
        reduced_sweep(panel.operator, omega, rhs, outputs=outputs, **args)


@pytest.mark.parametrize("load", [PointForce((0.31, 0.17)), BaseMotion(),
                                  OuterPressure(1.0)], ids=["force", "base", "pressure"])
def test_harmonic_response_rom_equals_direct(panel, load):
    """The panel's own sweep, reduced (the default for a uniform gap) and direct: the same
    transfer functions, pressures and fields."""
    f = np.linspace(2.0, 40.0, 25)
    kw = dict(plate_points=[(0.31, 0.17), (-0.2, 0.1)], pressure_points=[(0.0, 0.0)])
    rom = panel.harmonic_response(f, load, **kw)
    direct = panel.harmonic_response(f, load, method="direct", **kw)
    assert rom.method == "rom" and direct.method == "direct"
    assert rom.factorizations < direct.factorizations == f.size
    assert np.all(rom.error_estimate <= 1e-8)
    for a, b in [(rom.w[0], direct.w[0]), (rom.p, direct.p)]:
        assert np.max(np.abs(a - b) / np.abs(b).max(axis=0)) < 1e-8
    assert np.max(np.abs(rom.displacement[0] - direct.displacement[0])) \
        < 1e-7 * np.abs(direct.displacement[0]).max()


def test_harmonic_response_method_is_checked(panel):
    with pytest.raises(ValueError, match="method must be one of"):
        panel.harmonic_response([5.0], PointForce((0.3, 0.2)), method="fast")


def test_roundoff_is_eps_times_the_condition_number(paper_panel):
    """The round-off level reported with a reduced sweep: eps times the 1-norm condition
    number of the scaled operator at the expansion point (numpy's dense cond here)."""
    small = paper_panel(10e-3, 4)
    rhs, outputs = _problem(small, PointForce((0.31, 0.17)))
    om = OMEGA[:20]
    r = reduced_sweep(small.operator, om, rhs, outputs=outputs, max_points=1)
    sigma = om[np.argmin(np.abs(om - np.sqrt(om.min() * om.max())))]
    T = small.operator.matrix(sigma)
    d = 1.0 / np.sqrt(np.abs(T.diagonal()))
    kappa = np.linalg.cond((sp.diags(d) @ T @ sp.diags(d)).toarray(), 1)
    assert np.allclose(r.roundoff, np.finfo(float).eps * kappa, rtol=0.5)


def test_a_kept_reduced_model_serves_later_sweeps(panel):
    """Batches of one band share a ReducedModel: the later batches add no factorization and
    still agree with refined direct solves to the tolerance; a new load starts a new basis."""
    from skfem_narrowgap.solvers.reduced_model import ReducedModel

    rhs, outputs = _problem(panel, BaseMotion())
    kept = ReducedModel()
    first = reduced_sweep(panel.operator, OMEGA[::2], rhs, outputs=outputs, tol=1e-8,
                          reduced_model=kept)
    size, points = kept.basis.size, len(kept.basis.points)
    assert first.factorizations == points >= 1
    rhs_again, _ = _problem(panel, BaseMotion())  # equal, but other arrays: still the same
    second = reduced_sweep(panel.operator, OMEGA[1::2], rhs_again, outputs=outputs, tol=1e-8,
                           reduced_model=kept)
    assert second.factorizations == len(kept.basis.points) - points
    assert second.factorizations <= 1 and kept.basis.size >= size
    ref = _direct(panel, rhs, outputs["w 0"])[1::2]
    err = np.abs(second.outputs["w 0"][:, 0] - ref) / np.abs(ref).max()
    assert err.max() < 1e-7
    other, _ = _problem(panel, PointForce((0.31, 0.17)))
    reduced_sweep(panel.operator, OMEGA[::2], other, outputs=outputs, tol=1e-8,
                  reduced_model=kept)
    assert kept.basis.rhs is other and kept.factorizations > points


@pytest.mark.parametrize("spread", [1.0, 1e-3, 1e-8], ids=["clustered", "resonant", "sharp"])
def test_inverse_norm_against_the_smallest_singular_value(spread):
    """|M^-1|_2 by power iteration against numpy's SVD (1 / s_min), for stacks whose
    smallest singular values are clustered (the slowest case: a lower bound within 15 %) or
    one well apart (a mode at resonance: within 1 %)."""
    import scipy.linalg

    from skfem_narrowgap.solvers.reduced_basis import inverse_norm

    rng = np.random.default_rng(3)
    r, nf = 40, 12
    Q1 = np.linalg.qr(rng.standard_normal((nf, r, r)) + 1j * rng.standard_normal((nf, r, r)))[0]
    Q2 = np.linalg.qr(rng.standard_normal((nf, r, r)) + 1j * rng.standard_normal((nf, r, r)))[0]
    s = np.linspace(1.0, 3.0, r)
    s[0] = spread  # the smallest singular value
    M = Q1 @ (s[:, None] * Q2)
    start = rng.standard_normal((nf, r)) + 0j
    est = inverse_norm(scipy.linalg.lu_factor(M), start)
    exact = 1.0 / np.linalg.svd(M, compute_uv=False)[:, -1]
    assert np.all(est <= exact * (1 + 1e-6))  # a lower bound, but for round-off (eps cond)
    assert np.all(est >= (0.85 if spread == 1.0 else 0.99) * exact)


def test_the_residual_factor_gives_the_residual_norms(panel):
    """The residual norms from the kept products (few frequencies: no factor) and from the
    QR factor (many) both equal the residuals formed from the assembled operator."""
    from skfem_narrowgap.solvers.rom import _new_basis
    from skfem_narrowgap.solvers.rom_estimate import estimate

    rhs, outputs = _problem(panel, PointForce((0.31, 0.17)))
    basis = _new_basis(panel.operator, OMEGA, rhs, None)
    basis.add_point(OMEGA[30], 0.5 * OMEGA[30])
    few = basis.residual_factor(1)
    many = basis.residual_factor(10**6)
    assert few is None and many.shape[0] == many.shape[1] < panel.operator.n
    Z, _ = estimate(basis, OMEGA[:3])
    f, g = basis.coefficients(OMEGA[:3])
    by_products = basis.residual_norms(None, Z, f, -g)
    by_factor = basis.residual_norms(many, Z, f, -g)
    for i, w in enumerate(OMEGA[:3]):
        x = basis.d * (basis.V @ Z[:, i])
        exact = np.linalg.norm(basis.d * (panel.operator.matrix(w) @ x - rhs(w)))
        assert np.isclose(by_products[i], exact, rtol=1e-8)
        assert np.isclose(by_factor[i], exact, rtol=1e-8)


def test_estimates_in_blocks_equal_one_block(panel, monkeypatch):
    """Frequencies estimated in blocks of a bounded memory give the sweep of one block; both
    agree with refined direct solves."""
    from skfem_narrowgap.solvers import rom_estimate

    rhs, outputs = _problem(panel, BaseMotion())
    one = reduced_sweep(panel.operator, OMEGA, rhs, outputs=outputs, tol=1e-8)
    monkeypatch.setattr(rom_estimate, "BLOCK_BYTES", 1)  # one frequency a block
    blocks = reduced_sweep(panel.operator, OMEGA, rhs, outputs=outputs, tol=1e-8)
    assert np.allclose(blocks.outputs["w 0"], one.outputs["w 0"], rtol=1e-12, atol=0)
    ref = _direct(panel, rhs, outputs["w 0"])
    assert np.max(np.abs(blocks.outputs["w 0"][:, 0] - ref)) < 1e-7 * np.abs(ref).max()


def test_the_greedy_adds_a_point_at_each_peak_of_the_estimate():
    """Several expansion points a pass while more than PER_PASS peaks of the estimate are
    above the tolerance: the largest first, none at an existing point; the worst alone when
    few are."""
    from types import SimpleNamespace

    from skfem_narrowgap.solvers.reduced_basis import _Point
    from skfem_narrowgap.solvers.rom import PER_PASS, _new_points

    om = np.linspace(1.0, 40.0, 40)
    est = np.full(om.size, 1e-12)
    peaks = {3: 1e-3, 8: 1e-5, 12: 1e-2, 16: 1e-9, 20: 1e-4, 24: 1e-6, 28: 1e-7, 32: 3e-3}
    for i, v in peaks.items():
        est[i] = v
        est[i - 1] = est[i + 1] = v / 10
    basis = SimpleNamespace(points=[_Point(complex(om[3]), 1.0)])
    chosen = _new_points(om[::-1], est[::-1], 1e-8, basis, room=10)  # any frequency order
    # 7 peaks above 1e-8 (> PER_PASS = 4): of the 4 largest (12, 32, 3, 20) all but the one
    # at the existing point (3)
    assert PER_PASS == 4 and chosen == [om[12], om[32], om[20]]
    assert _new_points(om, est, 1e-8, basis, room=1) == [om[12]]
    few = np.where(est > 1e-5, est, 1e-12)  # 3 peaks above the tolerance: the worst alone
    assert _new_points(om, few, 1e-8, SimpleNamespace(points=[]), room=10) == [om[12]]


def test_local_bases_per_octave_equal_direct_solves(panel):
    """One basis per octave band (ReducedModel(octaves=1)): every frequency is solved on its
    band's basis, whose expansion points lie in that band, and the outputs agree with direct
    solves to the tolerance."""
    rhs, outputs = _problem(panel, PointForce((0.31, 0.17)))
    model = ReducedModel(octaves=1.0)
    r = reduced_sweep(panel.operator, OMEGA, rhs, outputs=outputs, tol=1e-8,
                      keep_states=False, reduced_model=model)
    ref = _direct(panel, rhs, outputs["w 0"])
    assert np.max(np.abs(r.outputs["w 0"][:, 0] - ref) / np.abs(ref)) < 1e-8
    assert r.direct.size == 0
    f = OMEGA / (2 * np.pi)
    assert sorted(model.band_models) == list(range(int(np.log2(f[0])), int(np.log2(f[-1])) + 1))
    for k, band in model.band_models.items():
        hz = np.array([p.sigma.real for p in band.basis.points]) / (2 * np.pi)
        assert np.all((2.0**k <= hz) & (hz < 2.0 ** (k + 1)))
    assert model.factorizations == r.factorizations


@pytest.mark.parametrize("octaves", [0, -1.0, True, "1", np.inf, 100])
def test_band_octaves_are_checked(octaves):
    with pytest.raises(ValueError, match="octaves must be None or a number of octaves"):
        ReducedModel(octaves=octaves)


def test_sweeps_of_several_right_hand_sides_share_their_factorizations(panel):
    """Two loads (a point force, the base motion) by reduced_sweeps: each output within the
    tolerance of refined direct solves, as alone, and the factorizations of the two together
    fewer than of each alone added (the points one load needs serve the other's basis)."""
    from skfem_narrowgap.solvers.rom import reduced_sweeps

    problems = [_problem(panel, load) for load in (PointForce((0.31, 0.17)), BaseMotion())]
    alone = [reduced_sweep(panel.operator, OMEGA, rhs, outputs=outputs, tol=1e-8)
             for rhs, outputs in problems]
    together = reduced_sweeps(panel.operator, OMEGA, [rhs for rhs, _ in problems],
                              outputs=problems[0][1], tol=1e-8)
    for (rhs, outputs), r in zip(problems, together, strict=True):
        ref = _direct(panel, rhs, outputs["w 0"])
        assert np.max(np.abs(r.outputs["w 0"][:, 0] - ref) / np.abs(ref)) < 1e-8
        assert np.all(r.error_estimate <= 1e-8) and r.direct.size == 0
    assert together[0].factorizations == together[1].factorizations
    assert together[0].factorizations < sum(a.factorizations for a in alone)


def test_sweeps_of_several_right_hand_sides_refuse_mismatched_models(panel):
    from skfem_narrowgap.solvers.rom import reduced_sweeps

    rhs, _ = _problem(panel, BaseMotion())
    with pytest.raises(ValueError, match=r"one ReducedModel per right-hand side \(2\), got 1"):
        reduced_sweeps(panel.operator, OMEGA, [rhs, rhs], reduced_models=[ReducedModel()])
    with pytest.raises(ValueError, match="share one octaves"):
        reduced_sweeps(panel.operator, OMEGA, [rhs, rhs],
                       reduced_models=[ReducedModel(), ReducedModel(octaves=1.0)])
    with pytest.raises(ValueError, match="at least one right-hand side"):
        reduced_sweeps(panel.operator, OMEGA, [])


def test_a_model_without_roundoff_gives_the_same_sweep(panel):
    """ReducedModel(roundoff=False) skips the condition estimates: the same outputs, bit for
    bit (the estimate does not touch the basis), and NaN round-off; a non-bool is refused."""
    rhs, outputs = _problem(panel, BaseMotion())
    with_it = reduced_sweep(panel.operator, OMEGA, rhs, outputs=outputs, tol=1e-6)
    without = reduced_sweep(panel.operator, OMEGA, rhs, outputs=outputs, tol=1e-6,
                            reduced_model=ReducedModel(roundoff=False))
    np.testing.assert_array_equal(without.outputs["w 0"], with_it.outputs["w 0"])
    assert np.all(np.isfinite(with_it.roundoff)) and np.all(np.isnan(without.roundoff))
    with pytest.raises(ValueError, match="roundoff must be True or False, got 'no'"):
        ReducedModel(roundoff="no")


def test_the_basis_stays_orthonormal_over_many_points(panel):
    """Three expansion points whose moments overlap: V^H V = I to round-off (a basis that
    loses orthogonality needs ever more points: a block Gram-Schmidt without re-projection
    against V after the columns' own projections gave 1.6e-12 here, 4e-9 on the stowed
    wing, and 4.7x its factorizations)."""
    from skfem_narrowgap.solvers.rom import _new_basis

    rhs, _ = _problem(panel, BaseMotion())
    basis = _new_basis(panel.operator, OMEGA, rhs, None)
    for i in (10, 30, 45):
        basis.add_point(OMEGA[i], 0.3 * OMEGA[i], refine=False)
    G = basis.V.conj().T @ basis.V
    assert np.abs(G - np.eye(basis.size)).max() < 1e-13
