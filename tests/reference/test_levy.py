"""The exact Levy solution of a plate simply supported on two opposite edges and free on the
others (reference/levy.py) against literature values and exact limits."""

import numpy as np
import pytest

from skfem_narrowgap.reference.levy import levy_characteristic, levy_ss_free_frequencies

E, NU, T, RHO = 70e9, 0.3, 2e-3, 2700.0
D_ALU = E * T**3 / (12 * (1 - NU**2))


def test_levy_square_matches_leissa():
    # Leissa (1973), SS-F-SS-F square, nu = 0.3: lambda = omega a^2 sqrt(rho t / D)
    leissa = [9.6314, 16.135, 36.726, 38.945, 46.738, 70.740]
    f, labels = levy_ss_free_frequencies(1.0, 1.0, E, NU, T, RHO, 6)
    lam = 2 * np.pi * f * np.sqrt(RHO * T / D_ALU)
    np.testing.assert_allclose(lam, leissa, rtol=5e-5)
    assert labels[:2] == [(1, "symmetric", 1), (1, "antisymmetric", 1)]


def test_levy_nu_zero_first_mode_is_the_beam():
    # with nu = 0, w = sin(pi x / Lx) satisfies M_y = V_y = 0 exactly
    f, labels = levy_ss_free_frequencies(1.3, 0.7, E, 0.0, T, RHO, 1)
    D = E * T**3 / 12
    beam = (np.pi / 1.3) ** 2 * np.sqrt(D / (RHO * T)) / (2 * np.pi)
    assert f[0] == pytest.approx(beam, rel=1e-12)
    assert labels[0] == (1, "symmetric", 1)


@pytest.mark.parametrize("Ly, ratio", [(1e-3, np.sqrt(1 - NU**2)), (1.0, None)])
def test_levy_beam_mode_is_below_plate_beam(Ly, ratio):
    # free edges: the bending mode lies below the cylindrical-bending value and tends to the
    # narrow beam E t^3/12 (ratio sqrt(1 - nu^2)) as Ly -> 0
    f, labels = levy_ss_free_frequencies(1.0, Ly, E, NU, T, RHO, 1)
    beam = np.pi**2 * np.sqrt(D_ALU / (RHO * T)) / (2 * np.pi)
    assert labels[0] == (1, "symmetric", 1)
    assert np.sqrt(1 - NU**2) * beam < f[0] < beam
    if ratio is not None:
        assert f[0] / beam == pytest.approx(ratio, rel=1e-5)
    else:
        assert f[0] / beam == pytest.approx(1.0, abs=0.03)


def test_levy_wide_plate_tends_to_edge_wave():
    # half-plane free edge (Konenkov): beta^4 = alpha^4 (1-nu)(3 nu - 1 + 2 sqrt(1-2nu+2nu^2))
    f, labels = levy_ss_free_frequencies(1.0, 100.0, E, NU, T, RHO, 2)
    beam = np.pi**2 * np.sqrt(D_ALU / (RHO * T)) / (2 * np.pi)
    edge = np.sqrt((1 - NU) * (3 * NU - 1 + 2 * np.sqrt(1 - 2 * NU + 2 * NU**2)))
    np.testing.assert_allclose(f / beam, edge, rtol=1e-6)
    assert {s for _, s, _ in labels} == {"symmetric", "antisymmetric"}


def test_levy_characteristic_is_continuous_at_beam_value():
    for symmetry in ("symmetric", "antisymmetric"):
        below = levy_characteristic(-1e-7, 3.0, 0.4, NU, symmetry)
        above = levy_characteristic(1e-7, 3.0, 0.4, NU, symmetry)
        assert below == pytest.approx(above, rel=1e-6)


def test_levy_bad_input():
    with pytest.raises(ValueError, match="Ly"):
        levy_ss_free_frequencies(1.0, 0.0, E, NU, T, RHO, 3)
    with pytest.raises(ValueError, match="n_modes"):
        levy_ss_free_frequencies(1.0, 1.0, E, NU, T, RHO, 0)
    with pytest.raises(ValueError, match="symmetry"):
        levy_characteristic(0.1, 1.0, 1.0, NU, "sym")
