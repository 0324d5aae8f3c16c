"""The solver contract (solvers/operator.py) and the solvers on it, against independent references.

References: plain scikit-fem (``condense`` + ``solve``) on the gap's own matrices; dense sums
and analytic derivatives of hand-made split operators; SciPy's ``eigh`` for a linear
eigenproblem; explicitly assembled block matrices of a coupled panel.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
from skfem import condense, solve

from skfem_narrowgap import GapFE, rectangle_mesh
from skfem_narrowgap.coupled.panel import CoupledPanel
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.fe.plates.material import PlateMaterial
from skfem_narrowgap.solvers.coefficients import constant, minus_omega_squared
from skfem_narrowgap.solvers.harmonic import sweep
from skfem_narrowgap.solvers.linalg import ScaledLU, check_omega
from skfem_narrowgap.solvers.nep import contour_roots, refine_eigenpair
from skfem_narrowgap.solvers.operator import DofMap, Field, SplitOperator, SplitVector, Term

OMEGA = 2 * np.pi * 20.0


def small_gap(**kw) -> GapFE:
    return GapFE(rectangle_mesh(0.49, 0.49, 8, 8), h0=3e-3, open=("left", "right"), **kw)


def test_scikit_fem_route_equals_gap_pressure():
    """The plugin's matrices are ordinary scikit-fem matrices: condense + solve gives the
    pressure of GapFE.pressure."""
    gap = small_gap()
    W = 1e-3  # m, uniform heave
    P = solve(*condense(gap.system_matrix(OMEGA), gap.load_vector(OMEGA, W), D=gap.open_dofs))
    ref = gap.pressure(OMEGA, W).dofs
    assert np.max(np.abs(P - ref)) <= 1e-12 * np.max(np.abs(ref))


def test_gap_operator_sweep_equals_scikit_fem():
    gap = small_gap()
    op = gap.operator()
    W = 2e-3
    omegas = 2 * np.pi * np.array([5.0, 40.0, 300.0])
    res = sweep(op, omegas, gap.operator_load(W), check_residual=True)
    for k, om in enumerate(omegas):
        P = solve(*condense(gap.system_matrix(om), gap.load_vector(om, W), D=gap.open_dofs))
        full = op.dofs.split(res.states[k])["pressure"]
        assert np.max(np.abs(full - P)) <= 1e-11 * np.max(np.abs(P))
    assert np.all(res.residual < 1e-13)


def test_varying_gap_operator_is_the_remainder():
    """A tilted gap with the viscothermal model is not separable: its operator is one
    remainder, equal to the re-assembled matrix on the free DOFs."""
    gap = GapFE(rectangle_mesh(0.49, 0.49, 6, 6), h0=lambda x, y: 3e-3 + 1e-3 * x,
                open=("perimeter",))
    op = gap.operator()
    assert not op.is_split and op.names == []
    f = gap.free_dofs
    ref = gap.system_matrix(OMEGA)[f][:, f]
    assert abs(op.matrix(OMEGA) - ref).max() <= 1e-14 * abs(ref).max()


def _random_split(n=12, seed=0):
    rng = np.random.default_rng(seed)
    mats = [sp.random(n, n, density=0.3, random_state=rng) + sp.eye(n) for _ in range(3)]
    terms = [Term("A", mats[0], constant(2.0)), Term("B", mats[1], minus_omega_squared),
             Term("C", mats[2], np.sin)]
    dofs = DofMap([Field("u", n, np.arange(n))])
    return SplitOperator(terms, dofs, symmetric=False), mats


def test_split_operator_matrix_and_derivative():
    op, (A, B, C) = _random_split()
    om = 3.0 + 0.4j
    ref = 2.0 * A - om**2 * B + np.sin(om) * C
    assert abs(op.matrix(om) - ref).max() <= 1e-14 * abs(ref).max()
    dref = -2 * om * B + np.cos(om) * C  # analytic; np.sin's derivative by differences
    assert abs(op.derivative(om) - dref).max() <= 1e-9 * abs(dref).max()
    x = np.arange(op.n) + 1j
    assert op.functional(om, x) == pytest.approx(complex(x @ (ref @ x)), rel=1e-13)


def test_with_coefficients_shares_the_matrices():
    op, (A, B, C) = _random_split()
    other = op.with_coefficients({"C": np.cos})
    om = 1.5
    ref = 2.0 * A - om**2 * B + np.cos(om) * C
    assert abs(other.matrix(om) - ref).max() <= 1e-14 * abs(ref).max()
    assert other.term("A").matrix is op.term("A").matrix


def test_dofmap_split_join_and_restriction():
    dofs = DofMap([Field("a", 5, np.array([0, 2, 4])), Field("b", 4, np.array([1, 3]))])
    x = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    parts = dofs.split(x)
    assert parts["a"].tolist() == [1.0, 0.0, 2.0, 0.0, 3.0]
    assert parts["b"].tolist() == [0.0, 4.0, 0.0, 5.0]
    assert np.array_equal(dofs.join(parts), x)
    assert np.array_equal(dofs.restriction("b") @ x, parts["b"])
    with pytest.raises(KeyError, match="no field 'c'"):
        dofs.block("c")


def test_split_vector():
    b = SplitVector((np.ones(3), np.arange(3.0)), (constant(2.0), minus_omega_squared))
    assert np.allclose(b(2.0), 2.0 - 4.0 * np.arange(3.0))


def test_scaled_lu_solves_real_and_complex_right_hand_sides():
    rng = np.random.default_rng(1)
    A = sp.random(30, 30, density=0.2, random_state=rng) + 10 * sp.eye(30)
    A = (A + A.T).tocsc()
    b = rng.standard_normal(30) + 1j * rng.standard_normal(30)
    x = ScaledLU(A).solve(b)
    assert np.linalg.norm(A @ x - b) <= 1e-12 * np.linalg.norm(b)


@pytest.mark.parametrize("bad, error, match", [
    ("5", TypeError, "one angular frequency"),
    (True, TypeError, "one angular frequency"),
    (np.array([1.0, 2.0]), TypeError, "one angular frequency"),
    (0.0, ValueError, "finite and nonzero"),
    (float("nan"), ValueError, "finite and nonzero"),
    (-1.0, ValueError, "> 0 rad/s when real"),
], ids=["string", "bool", "array", "zero", "nan", "negative"])
def test_check_omega(bad, error, match):
    with pytest.raises(error, match=match):
        check_omega(bad)


def test_rayleigh_iteration_on_a_linear_problem_equals_eigh():
    """T(omega) = K - omega^2 M, real symmetric: the eigenvalues are those of eigh."""
    rng = np.random.default_rng(2)
    n = 20
    R = rng.standard_normal((n, n))
    K = R @ R.T + n * np.eye(n)
    M = np.diag(rng.uniform(1.0, 2.0, n))
    op = SplitOperator([Term("K", sp.csr_matrix(K), constant(1.0)),
                        Term("M", sp.csr_matrix(M), minus_omega_squared)],
                       DofMap([Field("u", n, np.arange(n))]))
    lam, vec = sla.eigh(K, M)
    x0 = vec[:, 3] + 0.05 * rng.standard_normal(n)
    om, x, _, _ = refine_eigenpair(op, np.sqrt(lam[3]) * 1.02, x0.astype(complex), 1e-12, 20)
    assert om == pytest.approx(np.sqrt(lam[3]), rel=1e-12)
    assert op.residual_norm(om, x) < 1e-13


def test_contour_roots_find_every_root_in_the_sector():
    """T(omega) = diag(lambda_i - omega^2): the roots sqrt(lambda_i) in [r, 2r)."""
    lam = np.array([1.0, 2.2, 3.1, 3.9, 9.0, 20.0]) ** 2

    def T(om):
        return np.diag(lam - om**2)

    roots = sorted(o.real for o, _ in contour_roots(T, lam.size, 2.0, 4.0))
    assert np.allclose(roots, [2.2, 3.1, 3.9], rtol=1e-10)


def test_contour_roots_of_a_scalar_halve_only_where_a_root_is():
    """One unknown (m = 1): a damped oscillator k - omega^2 m + i omega c has its root
    omega = (i c + sqrt(4 k m - c^2)) / (2 m); the search halves only the sectors that hold
    it (the rank of A_0 cannot tell one root from several when m = 1), not every sector to
    the deepest level (511 contours of 4 x 64 points): per level at most the two sectors
    beside the root are halved, at most 1 + 4 x 8 contours."""
    k, mass, c = 4.0e4, 1.0, 40.0
    calls = []

    def T(om):
        calls.append(om)
        return np.array([[k - om**2 * mass + 1j * om * c]])

    roots = [om for om, _ in contour_roots(T, 1, 50.0, 800.0)]
    exact = (1j * c + np.sqrt(4 * k * mass - c**2)) / (2 * mass)
    # a root near a halving line is found from both sides (the caller merges them)
    assert roots and all(om == pytest.approx(exact, rel=1e-10) for om in roots)
    assert len(calls) <= (1 + 4 * 8) * 4 * 64


def test_coupled_operator_is_the_block_matrix():
    """T(omega) of a plate over a gap equals [[K - w^2 M, -C^T], [-C, A / (w^2 rho0)]] built
    here from the plate's and the gap's own matrices."""
    mesh = rectangle_mesh(0.5, 0.4, 4, 4)
    plate = Plate(mesh, PlateMaterial.isotropic(E=70e9, nu=0.3, thickness=2e-3, density=2700))
    gap = GapFE(mesh, h0=5e-3, open=("perimeter",))
    panel = CoupledPanel(plate, {"left": "clamped", "right": "clamped"}, gap)
    uf, pf = panel.free[0], gap.free_dofs
    om = 2 * np.pi * 30.0
    Kp = (plate.stiffness() - om**2 * plate.mass())[uf][:, uf]
    C = gap.coupling_matrix(plate.basis)[pf][:, uf]
    G = gap.system_matrix(om)[pf][:, pf] / (om**2 * gap.gas.density)
    ref = sp.bmat([[Kp, -C.T], [-C, G]]).toarray()
    T = panel.operator.matrix(om).toarray()
    assert np.max(np.abs(T - ref)) <= 1e-12 * np.max(np.abs(ref))
    assert panel.operator.names == ["K", "M", "C", "S", "Ma"]
    assert panel.operator.dofs.names == ["plate 0", "pressure"]
