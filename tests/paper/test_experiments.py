"""The rigid-panel experiments (Tables I and II): the model against the measurements and
against physical limits.

References, all independent of the code under test: the paper's stated numbers (the vacuum
frequencies, the quoted added mass and inertia at 3 mm, the range of shear wave numbers),
the measured frequencies and damping ratios of Tables I and II (paper.data) with tolerances
that reflect the documented model-vs-experiment difference, and exact limits (the inviscid
incompressible added mass and inertia, by series written here). The model curves over the
gap width (``gap_sweep``) are parameter studies: each point equals the direct call, and every
point goes through the executor given.
"""

import math

import numpy as np
import pytest

from skfem_narrowgap.paper.data import QUOTED, ROTATING_PANEL, TABLE_I, TABLE_II, TRANSLATING_PANEL
from skfem_narrowgap.paper.experiments import (
    ExperimentPanel,
    PhaseAndEigenvalue,
    fe_gap_load_factory,
    gap_sweep,
    gap_sweep_studies,
    phase_and_eigenvalue_table,
    rotating_panel,
    table1,
    table2,
    translating_panel,
)
from skfem_narrowgap.physics.gas import PAPER_AIR
from skfem_narrowgap.physics.narrow_gap import shear_wave_number

# The model's phase resonance against the measured f_n of Table I (section 3.1, "fair
# agreement", figure 5): 8 to 13 % above it at every gap, the documented difference between
# the model and the experiment (column "Δf (%)" of Table I in `narrowgap reproduce`'s report).
TABLE_I_F_OFFSET = (0.08, 0.13)
# Table II (section 3.2, figure 8): within 13 % either way (it changes sign near 10 mm).
TABLE_II_F_OFFSET = 0.13


@pytest.fixture(scope="module")
def t1():
    return {r["h0_mm"]: r for r in table1()}


@pytest.fixture(scope="module")
def t2():
    return {r["h0_mm"]: r for r in table2()}


def rows_of(table):
    """(h0 in mm, measured f_n in Hz) of each row of a table, with ids like "3mm"."""
    return [pytest.param(h0, f, id=f"{h0}mm") for h0, f, _ in table]


def test_translating_vacuum_frequency():
    """Section 3.1: "The eigenfrequency of the panel-spring system in vacuum is calculated to
    be 9.74 Hz" (sqrt(8 kappa / m) / 2 pi of eq. 22; the paper rounds to 0.01 Hz)."""
    assert TRANSLATING_PANEL.f_vacuum_hz == pytest.approx(9.74, abs=0.005)


def test_rotating_vacuum_frequency():
    """Section 3.2: "The eigenfrequency of the panel-spring system in vacuum was 2.96 Hz",
    used as stated; the spring data of eq. (29) would give about 10.4 Hz (paper README,
    point 4)."""
    assert ROTATING_PANEL.stiffness / ROTATING_PANEL.inertia == pytest.approx(
        (2 * math.pi * 2.96) ** 2)
    f_springs = math.sqrt(ROTATING_PANEL.stiffness_from_springs / ROTATING_PANEL.inertia)
    assert f_springs / (2 * math.pi) == pytest.approx(10.4, abs=0.05)


@pytest.mark.parametrize(("h0_mm", "f_measured"), rows_of(TABLE_I))
def test_table_I_phase_resonance(t1, h0_mm, f_measured):
    """Table I, measured f_n (phase resonance): the model 8-13 % above it."""
    offset = t1[float(h0_mm)]["f_phase_hz"] / f_measured - 1
    assert TABLE_I_F_OFFSET[0] < offset < TABLE_I_F_OFFSET[1]


@pytest.mark.parametrize(("h0_mm", "f_measured"), rows_of(TABLE_II))
def test_table_II_phase_resonance(t2, h0_mm, f_measured):
    """Table II, measured f_n (phase resonance): the model within 13 %."""
    assert abs(t2[float(h0_mm)]["f_phase_hz"] / f_measured - 1) < TABLE_II_F_OFFSET


# Damping against the measured xi: within a factor two where the model is well inside its
# range, h0 <= 35 mm (the 50 mm gaps have g = h0 / l = 0.102 and 0.078, no longer narrow).
@pytest.mark.parametrize(
    ("table", "h0_mm", "xi_measured"),
    [pytest.param(name, h0, xi, id=f"{name}-{h0}mm")
     for name, table in (("I", TABLE_I), ("II", TABLE_II)) for h0, _, xi in table if h0 <= 35])
def test_damping_ratio_against_the_measurement(t1, t2, table, h0_mm, xi_measured):
    xi = {"I": t1, "II": t2}[table][float(h0_mm)]["xi_eig_pct"]
    assert abs(math.log(xi / xi_measured)) < math.log(2)


def test_trends_follow_the_measurements(t1, t2):
    """One row per measured gap, in the tables' order (h0 decreasing); as the gap closes the
    frequency falls and the damping rises, as measured (figures 5, 6, 8, 9)."""
    for t, measured in ((t1, TABLE_I), (t2, TABLE_II)):
        assert list(t) == [float(h) for h, _, _ in measured]
        assert np.all(np.diff([f for _, f, _ in measured]) < 0)
        assert np.all(np.diff([xi for _, _, xi in measured]) > 0)
        assert np.all(np.diff([r["f_phase_hz"] for r in t.values()]) < 0)
        assert np.all(np.diff([r["xi_eig_pct"] for r in t.values()]) > 0)


def test_translating_added_mass_at_3mm(t1):
    """Section 3.1, after Table I: "the added mass for a gap of 3 mm is 20 kg, while the mass
    of the panel itself is only 2.5 kg", extracted from the shift of the phase resonance."""
    e = TRANSLATING_PANEL
    assert e.mass == pytest.approx(QUOTED["translating_panel_mass_kg"], abs=0.05)
    w_measured = 2 * math.pi * TABLE_I[-1][1]  # 3.223 Hz at 3 mm
    # the paper's 20 kg is that of the measured frequency, K / w^2 - m = 20.5 kg (two figures)
    assert e.stiffness / w_measured**2 - e.mass == pytest.approx(
        QUOTED["translating_added_mass_3mm_kg"], abs=0.5)
    # the model's phase resonance lies 8-13 % above the measured one (Table I), so its added
    # mass lies in [K / (1.13 w)^2 - m, K / (1.08 w)^2 - m] = [15.5, 17.2] kg, below the 20 kg
    lo, hi = (e.stiffness / ((1 + d) * w_measured) ** 2 - e.mass for d in TABLE_I_F_OFFSET[::-1])
    assert lo < t1[3.0]["added_mass_kg"] < hi < QUOTED["translating_added_mass_3mm_kg"]
    # the definition: at the phase resonance the springs balance the total mass
    w_p = 2 * math.pi * t1[3.0]["f_phase_hz"]
    assert t1[3.0]["added_mass_kg"] == pytest.approx(e.stiffness / w_p**2 - e.mass, rel=1e-9)


def test_rotating_added_inertia_at_3mm(t2):
    """Section 3.2: "For a gap of 3 mm the added mass moment of inertia due to the air is
    5.5 kg m^2". The model's phase resonance lies within 13 % of the measured 1.421 Hz
    (Table II), so its added inertia I (f_vac^2 / f^2 - 1) lies in the band that bound gives,
    [3.7, 7.2] kg m^2, which holds the paper's 5.5 kg m^2."""
    e = ROTATING_PANEL
    ratio = e.f_vacuum_hz / TABLE_II[-1][1]
    lo, hi = (e.inertia * ((ratio / (1 + d)) ** 2 - 1)
              for d in (TABLE_II_F_OFFSET, -TABLE_II_F_OFFSET))
    assert lo < QUOTED["rotating_added_inertia_3mm_kgm2"] < hi
    assert lo < t2[3.0]["added_inertia_kgm2"] < hi


@pytest.mark.parametrize(
    ("experiment", "f_max_hz", "key"),
    [pytest.param(TRANSLATING_PANEL, 10.0, "translating_s_range", id="translating"),
     pytest.param(ROTATING_PANEL, 3.0, "rotating_s_range", id="rotating")])
def test_shear_wave_numbers_of_the_experiments(t1, t2, experiment, f_max_hz, key):
    """Sections 3.1 and 3.2: gaps of 3 to 50 mm over the frequency ranges of interest, 1 to
    10 Hz and 1 to 3 Hz: "The shear wave number ... varied between 1.9 and 100" (and "1.9
    and 55"); 2 % for the paper's two figures. Every measured resonance lies in the range."""
    s_min, s_max = QUOTED[key]
    s = shear_wave_number(2 * math.pi * np.array([1.0, f_max_hz]), np.array([3e-3, 50e-3]),
                          PAPER_AIR)
    assert s[0] == pytest.approx(s_min, rel=0.02)
    assert s[1] == pytest.approx(s_max, rel=0.02)
    rows = (t1 if experiment is TRANSLATING_PANEL else t2).values()
    assert all(s_min < r["shear_wave_number"] < s_max for r in rows)


def test_viscosity_adds_mass_and_damping(t1, t2):
    """Section 4.4's observation holds for the rigid panels too: the viscous model's
    frequency lies below the inviscid one, and the inviscid model has no damping."""
    for t in (t1, t2):
        for r in t.values():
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


def test_inviscid_incompressible_added_inertia_of_the_rotating_panel():
    """Inviscid, nearly incompressible gap: the added inertia about x = 0 is rho0/h0 times
    int x phi dA, -lap phi = x on [-a, a] x [-b, b], phi = 0 on the edge (pressure
    p = rho0 omega^2 alpha phi / h0). Single (Levy) series: with k = n pi / 2b, n odd,
    x = sum (4 / n pi) (-1)^((n-1)/2) x cos(k y), and -X'' + k^2 X = x, X(+-a) = 0 gives
    X = (x - a sinh(k x) / sinh(k a)) / k^2,
    int x phi dA = sum 4 / (b k^4) (2 a^3 / 3 - 2 a^2 coth(k a) / k + 2 a / k^2)."""
    a, b, h0 = ROTATING_PANEL.lx, ROTATING_PANEL.ly, 10e-3
    k = np.arange(1, 20001, 2) * np.pi / (2 * b)
    terms = 4 / (b * k**4) * (2 * a**3 / 3 - 2 * a**2 / (k * np.tanh(k * a)) + 2 * a / k**2)
    expected = PAPER_AIR.density / h0 * terms[::-1].sum()  # ~1.71 kg m^2
    p = rotating_panel(h0, "inviscid")
    assert p.added_mass(2 * math.pi * 0.01) == pytest.approx(expected, rel=2e-5)


@pytest.mark.parametrize("kind", ["translating", "rotating"])
@pytest.mark.slow
def test_gap_sweep_points_equal_direct_calls_and_go_through_the_executor(kind, recording):
    """The model curves (figures 5, 6, 8, 9) at three gap widths, one of them overdamped for
    the rotating panel (2.5 mm: no eigenvalue entries): every entry is the direct call's
    number, and each gap width is one point of the viscous study and one of the inviscid one,
    submitted to the executor."""
    h0 = [2.5e-3, 10e-3, 60e-3]
    pool = recording()
    curves = gap_sweep(kind, np.array(h0), executor=pool)
    assert [(c[2]["h0_m"], c[2]["model"]) for c in pool.calls] == (
        [(h, "viscothermal") for h in h0] + [(h, "inviscid") for h in h0])
    make = translating_panel if kind == "translating" else rotating_panel
    assert curves["h0_mm"] == [1e3 * h for h in h0]
    for i, h in enumerate(h0):
        r = make(h, "viscothermal").response()
        assert curves["f_phase_hz"][i] == r.f_phase_hz
        assert curves["xi_phase_pct"][i] == 100 * r.xi_phase
        assert curves["f_eig_hz"][i] == r.f_eig_hz
        assert curves["xi_eig_pct"][i] == (None if r.xi_eig is None else 100 * r.xi_eig)
        f_inv = make(h, "inviscid").phase_resonance() / (2 * math.pi)
        assert curves["f_inviscid_hz"][i] == f_inv
    assert curves == gap_sweep(kind, h0)  # serially, the same


@pytest.mark.parametrize("make, h0", [(translating_panel, 10e-3), (rotating_panel, 2.5e-3)])
def test_phase_and_eigenvalue_is_the_response_without_the_amplitude_resonance(make, h0):
    """The model curves' task gives RigidPanel.response()'s numbers, bit for bit: at 10 mm
    (an eigenvalue) and on the rotating panel at 2.5 mm (overdamped: None), with fewer gap
    loads (no amplitude resonance)."""
    calls = []
    panel = make(h0, "viscothermal")
    load = panel.gap_load
    panel.gap_load = lambda omega: calls.append(np.size(omega)) or load(omega)
    row = PhaseAndEigenvalue()(panel).columns
    n_task = len(calls)
    r = make(h0, "viscothermal").response()
    assert row == {"f_phase_hz": [r.f_phase_hz], "xi_phase": [r.xi_phase],
                   "f_eig_hz": [r.f_eig_hz], "xi_eig": [r.xi_eig]}
    assert (r.xi_eig is None) == (make is rotating_panel)
    panel.response()
    assert len(calls) - n_task > n_task // 2  # the response evaluates the load more often
    assert PhaseAndEigenvalue().request() == {"kind": "phase_and_eigenvalue"}


@pytest.mark.parametrize("kind, fe", [("translating", False), ("rotating", False),
                                      ("translating", True)])
def test_phase_and_eigenvalue_table_is_the_tables_columns(t1, t2, kind, fe):
    """The three columns the finite element gap adds to Tables I and II, without the rest of
    the tables: table1/table2's numbers, bit for bit, with the series load and with a (coarse)
    finite element gap; the progress names each gap."""
    keys = ("h0_mm", "f_phase_hz", "f_eig_hz", "xi_eig_pct")
    if fe:
        factory = fe_gap_load_factory(kind, 4, "Q2")
        table = table1 if kind == "translating" else table2
        full = table(gap_load_factory=fe_gap_load_factory(kind, 4, "Q2"))
    else:
        factory, full = None, list((t1 if kind == "translating" else t2).values())
    said = []
    rows = phase_and_eigenvalue_table(kind, gap_load_factory=factory, progress=said.append)
    assert rows == [{k: r[k] for k in keys} for r in full]
    measured = TABLE_I if kind == "translating" else TABLE_II
    assert len(said) == len(measured) and said[0].endswith(f"(1/{len(measured)})")
    with pytest.raises(ValueError, match="kind must be 'translating' or 'rotating'"):
        phase_and_eigenvalue_table("x")


def test_gap_sweep_studies_and_bad_kind():
    viscous, inviscid = gap_sweep_studies("rotating", [3e-3])
    assert viscous.points == [{"kind": "rotating", "h0_m": 3e-3, "model": "viscothermal"}]
    assert inviscid.points == [{"kind": "rotating", "h0_m": 3e-3, "model": "inviscid"}]
    assert isinstance(viscous.build, ExperimentPanel) and viscous.keys != inviscid.keys
    assert isinstance(viscous.task, PhaseAndEigenvalue)
    with pytest.raises(ValueError, match="kind must be 'translating' or 'rotating', got 'x'"):
        gap_sweep("x", [3e-3])
    with pytest.raises(ValueError, match="kind must be 'translating' or 'rotating', got 'x'"):
        ExperimentPanel()({"kind": "x", "h0_m": 3e-3})


def test_the_rigs_name_their_motion():
    """The translating rig reports an added mass (kg), the rotating one an added inertia
    (kg m^2)."""
    from skfem_narrowgap.paper.experiments import rotating_panel, translating_panel

    assert translating_panel(10e-3).motion == "translation"
    assert rotating_panel(10e-3).motion == "rotation"
    assert "added inertia" in repr(rotating_panel(10e-3).response())


def test_each_load_is_evaluated_once_per_frequency():
    """once_per_frequency: the load's own values, bit for bit, one call per frequency (scalar
    or array, told apart by dtype and shape), an array returned as a copy; the panels' series
    load is wrapped, so a response scans its grid of frequencies once (the series called
    directly for the reference values)."""
    from skfem_narrowgap.paper.experiments import once_per_frequency
    from skfem_narrowgap.reference.analytical import translating_panel_force
    from skfem_narrowgap.reference.rigid import RigidPanel

    calls = []

    def load(omega):
        calls.append(np.shape(omega))
        return translating_panel_force(omega, 3e-3, TRANSLATING_PANEL.lx,
                                       TRANSLATING_PANEL.ly, PAPER_AIR, "viscothermal")

    z = once_per_frequency(load)
    grid = np.linspace(10.0, 100.0, 5)
    first = z(grid)
    first[0] = 0  # the caller's copy
    assert np.array_equal(z(grid), load(grid)) and z(60.0) == load(60.0)
    assert z(60.0 + 0j) == load(60.0 + 0j) and z(grid[:2]).shape == (2,)
    assert calls.count((5,)) == 2 and calls.count(()) == 4  # twice here: once each for z
    calls.clear()
    plain = RigidPanel(TRANSLATING_PANEL.mass, TRANSLATING_PANEL.stiffness, load).response()
    n_plain = len(calls)
    calls.clear()
    wrapped = translating_panel(3e-3)
    assert RigidPanel(wrapped.mass, wrapped.stiffness, once_per_frequency(load)).response() \
        == plain == wrapped.response()
    assert calls.count((81,)) == 1 and len(calls) < n_plain  # the grid once, not twice


@pytest.mark.parametrize("make", [translating_panel, rotating_panel])
@pytest.mark.parametrize("h0_mm", [3.0, 50.0])
def test_damped_eigenfrequency_is_the_continuation_root(make, h0_mm):
    """The secant root from the oscillator's guess is RigidPanel's continuation root (the
    independent method) at the narrowest and the widest gap; a dashpot past critical
    damping (c > 2 sqrt(K m), Z = -i omega c) has none."""
    from skfem_narrowgap.paper.experiments import damped_eigenfrequency
    from skfem_narrowgap.reference.rigid import RigidPanel

    panel = make(h0_mm * 1e-3)
    we = damped_eigenfrequency(panel.mass, panel.stiffness, panel.gap_load,
                               panel.phase_resonance())
    assert we == pytest.approx(panel.eigenfrequency(), rel=1e-11)
    c = 2.5 * math.sqrt(panel.stiffness * panel.mass)
    wp = RigidPanel(panel.mass, panel.stiffness, lambda w: -1j * w * c).phase_resonance()
    assert damped_eigenfrequency(panel.mass, panel.stiffness, lambda w: -1j * w * c,
                                 wp) is None
