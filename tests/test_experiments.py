"""The rigid-panel experiments (Tables I and II): the model against the measurements and
against physical limits."""

import math

import numpy as np
import pytest

from skfem_narrowgap.paper.data import ROTATING_PANEL, TABLE_I, TABLE_II, TRANSLATING_PANEL
from skfem_narrowgap.paper.experiments import rotating_panel, table1, table2, translating_panel


@pytest.fixture(scope="module")
def t1():
    return table1()


@pytest.fixture(scope="module")
def t2():
    return table2()


def test_vacuum_frequencies():
    assert TRANSLATING_PANEL.f_vacuum_hz == pytest.approx(9.74, abs=0.005)
    assert ROTATING_PANEL.stiffness / ROTATING_PANEL.inertia == pytest.approx(
        (2 * math.pi * 2.96) ** 2)
    # README point 4: the spring data would give about 10.4 Hz
    f_springs = math.sqrt(ROTATING_PANEL.stiffness_from_springs / ROTATING_PANEL.inertia)
    assert f_springs / (2 * math.pi) == pytest.approx(10.4, abs=0.05)


def test_tables_have_one_row_per_measurement(t1, t2):
    assert [r["h0_mm"] for r in t1] == [float(h) for h, _, _ in TABLE_I]
    assert [r["h0_mm"] for r in t2] == [float(h) for h, _, _ in TABLE_II]
    for r in t1:
        for key in ("f_measured_hz", "xi_measured_pct", "f_phase_hz", "f_eig_hz", "xi_eig_pct",
                    "f_inviscid_hz", "shear_wave_number", "added_mass_kg"):
            assert key in r
    assert "added_inertia_kgm2" in t2[0]


def test_model_follows_the_measurements(t1, t2):
    """Against the experiments (independent data): the paper calls the agreement 'fair'.
    Frequencies within 13 % at every gap, the trends (frequency down, damping up as the gap
    closes) the same, damping within a factor two where the model is well inside its range
    (h0 <= 35 mm; the translating panel's 50 mm gap has g = 0.102)."""
    for t in (t1, t2):
        f = np.array([r["f_phase_hz"] for r in t])
        xi = np.array([r["xi_eig_pct"] for r in t])
        fm = np.array([r["f_measured_hz"] for r in t])
        xim = np.array([r["xi_measured_pct"] for r in t])
        assert np.all(np.abs(f / fm - 1) < 0.13)
        assert np.all(np.diff(f) < 0) and np.all(np.diff(xi) > 0)  # rows: h0 decreasing
        inside = np.array([r["h0_mm"] <= 35 for r in t])
        assert np.all(np.abs(np.log(xi[inside] / xim[inside])) < math.log(2))


def test_viscosity_adds_mass_and_damping(t1, t2):
    """Section 4.4's observation holds for the rigid panels too: the viscous model's
    frequency lies below the inviscid one, and the inviscid model has no damping."""
    for t in (t1, t2):
        for r in t:
            assert r["f_phase_hz"] < r["f_inviscid_hz"]
    r_inv = translating_panel(3e-3, "inviscid").response()
    assert abs(r_inv.xi_eig) < 1e-6


def test_inviscid_incompressible_added_mass_of_a_square():
    """Inviscid, nearly incompressible gap (k -> 0): the added mass is rho0/h0 times the
    integral of phi, -lap phi = 1 on the square of side L, phi = 0 on its edge:
    int phi = 0.0351442 L^4 (the torsion constant of a square bar, J = 0.1406 L^4 = 4 int phi)."""
    h0 = 3e-3
    p = translating_panel(h0, "inviscid")
    L = 2 * TRANSLATING_PANEL.lx
    expected = 1.2 / h0 * 0.0351442 * L**4
    assert p.added_mass(2 * math.pi * 0.01) == pytest.approx(expected, rel=2e-5)


def test_added_mass_definition_consistent(t1):
    r = t1[-1]
    wp = 2 * math.pi * r["f_phase_hz"]
    p = translating_panel(r["h0_mm"] * 1e-3)
    assert r["added_mass_kg"] == pytest.approx(p.added_mass(wp), rel=1e-9)


def test_rotating_panel_uses_the_moment():
    p = rotating_panel(10e-3, "inviscid")
    # thin rotating panel: inertia ~ rho0/h0 int int x (lap^-1 x) dA, positive and a few kg m^2
    assert 0.5 < p.added_mass(2 * math.pi * 0.01) < 5.0
