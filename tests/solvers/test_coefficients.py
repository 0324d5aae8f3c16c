"""The coefficients of split operators: constants fold, equal coefficients merge, and the
merged operator is the same function of omega; gap scalars are equal exactly when their gap
physics is."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from skfem_narrowgap import GapFE, rectangle_mesh
from skfem_narrowgap.coupled.gap_block import GapBlock, GapScalar
from skfem_narrowgap.physics.gas import air
from skfem_narrowgap.solvers.coefficients import constant, merge_terms, minus_omega_squared

OMEGAS = (3.0, 250.0 + 0j, 1800.0 + 40.0j)  # rad/s; complex as in an eigenvalue search


def _sqrt_coefficient(omega):
    return np.sqrt(1j * omega)


def _random_matrix(rng, n=7):
    A = sp.random(n, n, density=0.4, random_state=rng, dtype=float)
    return (A + A.T).tocsr()


def test_merged_terms_are_the_same_operator():
    """Two constants (1 and 0.02i) fold into one, two equal gap scalars into one, -omega^2
    and a plain function stay: 6 terms become 4, and sum f_k(omega) A_k is unchanged at
    real and complex omega (the sums are of entries: to round-off)."""
    rng = np.random.default_rng(3)
    mesh = rectangle_mesh(0.1, 0.1, 3, 3)
    g1, g2 = (GapBlock(GapFE(mesh, h0=1e-3)) for _ in range(2))
    fs = [constant(1.0), minus_omega_squared, GapScalar(g1, 0), constant(0.02j),
          GapScalar(g2, 0), _sqrt_coefficient]
    As = [_random_matrix(rng) for _ in fs]
    mf, mA = merge_terms(fs, As)
    assert len(mf) == 4
    assert mf[0] == constant(1.0)  # the folded constant comes first
    for w in OMEGAS:
        full = sum(complex(f(w)) * A for f, A in zip(fs, As, strict=True)).toarray()
        merged = sum(complex(f(w)) * A for f, A in zip(mf, mA, strict=True)).toarray()
        assert np.allclose(merged, full, rtol=1e-14, atol=1e-14 * np.abs(full).max())


def test_nothing_merges_that_is_not_known_to_be_equal():
    """Distinct plain functions (even the same code) and scalars of different gaps stay
    apart; lists of unequal length are refused, naming both lengths."""
    rng = np.random.default_rng(4)
    mesh = rectangle_mesh(0.1, 0.1, 3, 3)
    a, b = GapBlock(GapFE(mesh, h0=1e-3)), GapBlock(GapFE(mesh, h0=2e-3))
    fs = [GapScalar(a, 0), GapScalar(b, 0), GapScalar(a, 1), lambda w: w, lambda w: w]
    mf, _ = merge_terms(fs, [_random_matrix(rng) for _ in fs])
    assert len(mf) == 5
    with pytest.raises(ValueError, match="got 2 and 1"):
        merge_terms([constant(), constant()], [_random_matrix(rng)])


def test_gap_scalars_equal_when_their_physics_is():
    """Equal h0, gas and model: equal and with one hash, and the same numbers at every omega
    (checked, not assumed); another gas or model: unequal; a varying gap equals itself only."""
    mesh = rectangle_mesh(0.1, 0.1, 3, 3)
    a, b = GapBlock(GapFE(mesh, h0=1e-3)), GapBlock(GapFE(mesh, h0=1e-3))
    assert GapScalar(a, 1) == GapScalar(b, 1) and hash(GapScalar(a, 1)) == hash(GapScalar(b, 1))
    assert GapScalar(a, 0) != GapScalar(a, 1)
    for w in OMEGAS:
        assert GapScalar(a, 0)(w) == GapScalar(b, 0)(w)
    thin_air = air(pressure=50000.0)
    assert GapScalar(GapBlock(GapFE(mesh, h0=1e-3, gas=thin_air)), 0) != GapScalar(a, 0)
    assert GapScalar(GapBlock(GapFE(mesh, h0=1e-3, model="isothermal")), 0) != GapScalar(a, 0)
    varying = [GapBlock(GapFE(mesh, h0=lambda x, y: 1e-3 + 0 * x)) for _ in range(2)]
    assert GapScalar(varying[0], 0) == GapScalar(varying[0], 0)
    assert GapScalar(varying[0], 0) != GapScalar(varying[1], 0)
    with pytest.raises(ValueError, match="index must be 0"):
        GapScalar(a, 2)
