"""The flexible panel of section 4.4 (flexible_panel.py): first coupled mode against the gap.

References, all independent of the code under test:

* the panel data of eq. (37) (mass, bending stiffness by hand) and the exact Levy solution
  of its vacuum mode (levy.py);
* the paper's generalized added masses, 22 kg at 10 mm and 82 kg at 3 mm (paper.QUOTED);
* convergence rates: the BFS plate O(h^4) (gap mesh fixed), the Q1 gap O(h^2) (plate fixed);
  the Richardson limits of two gap discretizations (Q1 quads, P1 triangles) agree;
  non-matching plate and gap meshes against the matching ones;
* derived limits: the inviscid model is lossless (real eigenvalue) with the incompressible
  added mass ~ 1/h0; the viscous one at large shear wave number s approaches it as
  Re(1/B) = 1 + sqrt(2)/s: f_inv/f_visc - 1 = xi = m_a/(m_gen + m_a) / (sqrt(2) s);
* the sweeps are parameter studies: their points go through the executor given, and a sweep
  into a results directory resumes from it without computing again.

Time dependence exp(i omega t), SI units.
"""

import re
from functools import cache

import numpy as np
import pytest

from skfem_narrowgap.coupled.panel import CoupledPanel
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.paper import flexible_panel
from skfem_narrowgap.paper.data import FLEXIBLE_PANEL, QUOTED
from skfem_narrowgap.paper.flexible_panel import (
    ASCENT_PRESSURES_PA,
    PANEL_BCS,
    QUOTED_ADDED_MASS_KG,
    FirstMode,
    ascent_pressure_study,
    ascent_pressure_sweep,
    first_mode,
    flexible_panel_study,
    flexible_panel_sweep,
    mesh_refinement,
    panel_at,
    panel_mass,
    panel_material,
    panel_system,
)
from skfem_narrowgap.physics.gas import PAPER_AIR, air
from skfem_narrowgap.reference.levy import levy_ss_free_frequencies
from skfem_narrowgap.study.result import StudyError

P = FLEXIBLE_PANEL


@cache
def mode(n_plate, n_gap, h0=10e-3, kind="quad"):
    """First mode with a plate of n_plate^2 BFS and a gap of n_gap^2 Q1 (or 2 n_gap^2 P1)."""
    if kind == "quad":
        return first_mode(panel_system(h0, n_plate, gap_elements=n_gap))
    mesh = rectangle_mesh(P["lx"], P["ly"], n_plate, n_plate)
    gap = GapFE(rectangle_mesh(P["lx"], P["ly"], n_gap, n_gap, kind="tri"), h0=h0,
                open=("perimeter",))
    return first_mode(CoupledPanel(Plate(mesh, panel_material()), PANEL_BCS, gap))


def ratio(a, b, c, key):
    """(a - b) / (b - c) for three meshes halving h: 2^p for an O(h^p) error."""
    return (a[key] - b[key]) / (b[key] - c[key])


def test_panel_data_of_eq37():
    """Mass rho t 2lx 2ly = 2.3496 kg; D = E t^3 / (12 (1 - nu^2)) = 4161.5 N m."""
    assert panel_mass() == pytest.approx(1122.2 * 1e-3 * 1.675 * 1.25, rel=1e-14)
    assert panel_mass() == pytest.approx(2.3496, abs=1e-4)
    mat = panel_material()
    D = 4.5444e13 * 1e-9 / (12 * (1 - 0.3**2))
    assert mat.D[0, 0] == pytest.approx(D, rel=1e-14) and D == pytest.approx(4161.5, rel=1e-4)
    assert mat.D[0, 1] == pytest.approx(0.3 * D, rel=1e-14)
    assert mat.mass_per_area == pytest.approx(1.1222, rel=1e-14)
    assert QUOTED_ADDED_MASS_KG == {10: 22.0, 3: 82.0}


def test_vacuum_frequency_is_the_levy_solution():
    """The vacuum mode the first coupled mode continues from: the exact (Levy) 33.0874 Hz."""
    exact = levy_ss_free_frequencies(2 * P["lx"], 2 * P["ly"], P["youngs_modulus"],
                                     P["poisson_ratio"], P["thickness"], P["density"], 1)[0][0]
    assert mode(16, 16)["f_vacuum_hz"] == pytest.approx(exact, rel=1e-5)
    assert mode(16, 16)["residual"] < 1e-12


@pytest.mark.parametrize("h0_mm", [10, 3])
def test_added_mass_quoted_in_the_paper(h0_mm):
    """Generalized added mass of the first mode on the paper's 16 x 16 mesh: 22 kg at 10 mm
    and 82 kg at 3 mm (the paper's text), mode at unit mean-square displacement."""
    row = mode(16, 16, h0_mm * 1e-3)
    # Section 4.4, the paragraph after the captions of figures 11-13: "For a gap of 10 mm the
    # generalized added mass is 22 kg, while for a gap of 3 mm the added mass is 82 kg."
    # 3 %: the paper gives two significant figures (22 +- 0.5 kg is 2.3 %) and its figures
    # survive only as captions, so no closer reading of its curve exists.
    assert row["added_mass_kg"] == pytest.approx(QUOTED[f"flexible_added_mass_{h0_mm}mm_kg"],
                                                 rel=0.03)
    # the definition: m_gen (f_vac^2 / f^2 - 1) with m_gen the panel mass
    assert row["added_mass_kg"] == pytest.approx(
        panel_mass() * ((row["f_vacuum_hz"] / row["f1_hz"]) ** 2 - 1), rel=1e-9)


def test_plate_discretization_converges_as_h4():
    """Gap mesh fixed (16 x 16 Q1), plate 4, 8, 16 BFS: f1 and xi converge as h^4."""
    rows = [mode(n, 16) for n in (4, 8, 16)]
    assert ratio(*rows, "f1_hz") == pytest.approx(16.0, rel=0.1)
    assert ratio(*rows, "xi_pct") == pytest.approx(16.0, rel=0.1)
    assert ratio(*rows, "f_vacuum_hz") == pytest.approx(16.0, rel=0.1)


def test_gap_discretization_converges_as_h2():
    """Plate fixed (8 x 8 BFS), gap 8, 16, 32 Q1: f1 and xi converge as h^2."""
    rows = [mode(8, n) for n in (8, 16, 32)]
    assert ratio(*rows, "f1_hz") == pytest.approx(4.0, rel=0.05)
    assert ratio(*rows, "xi_pct") == pytest.approx(4.0, rel=0.05)
    assert rows[0]["f_vacuum_hz"] == pytest.approx(rows[2]["f_vacuum_hz"], rel=1e-12)


@pytest.mark.parametrize("n", [8, 16])
def test_nonmatching_meshes_agree_with_matching_ones(n):
    """Plate n x n on a 2n x 2n gap is close to plate 2n x 2n on the same gap (only the plate
    error, O(h^4), differs) and much closer than the matching n x n one (gap error O(h^2))."""
    coarse, mixed, fine = mode(n, n), mode(n, 2 * n), mode(2 * n, 2 * n)
    d_mixed = abs(mixed["f1_hz"] - fine["f1_hz"]) / fine["f1_hz"]
    d_coarse = abs(coarse["f1_hz"] - fine["f1_hz"]) / fine["f1_hz"]
    assert d_mixed < 3e-5 and d_mixed < d_coarse / 100
    assert abs(mixed["xi_pct"] - fine["xi_pct"]) < 1e-2 * abs(coarse["xi_pct"] - fine["xi_pct"])


def test_triangle_gap_under_a_quad_plate_has_the_same_limit():
    """P1 triangles (8, 16, 32 per side, two per square) under the 8 x 8 quad plate converge
    as h^2; their Richardson limit equals that of the Q1 quad gap."""
    tri = [mode(8, n, kind="tri") for n in (8, 16, 32)]
    quad = [mode(8, n) for n in (16, 32)]
    assert ratio(*tri, "f1_hz") == pytest.approx(4.0, rel=0.05)

    def limit(a, b, key):
        return b[key] + (b[key] - a[key]) / 3

    for key in ("f1_hz", "xi_pct"):
        lt, lq = limit(*tri[1:], key), limit(*quad, key)
        err = abs(quad[1][key] - lq)  # the finest quad result's error, for scale
        assert abs(lt - lq) < 0.01 * err


def test_viscous_and_inviscid_models():
    """Inviscid (B = 1, n = gamma): no loss, a real eigenvalue, and the incompressible added
    mass ~ 1/h0 (m_a h0 constant to the compressibility correction, ~(f/f_acoustic)^2);
    viscous: lower frequency at every gap, approaching the inviscid one at large s as
    f_inv/f - 1 = xi = m_a / (m_gen + m_a) / (sqrt(2) s) (Re and Im of 1/B = 1 + (1 - i)
    sqrt(2)/s)."""
    gaps = (3, 10, 20, 50)
    msgs = []
    rows = flexible_panel_sweep(gaps, 8, progress=msgs.append)
    assert len(msgs) == len(gaps) and "h0 = 3 mm" in msgs[0]
    for r in rows:
        assert r["f1_hz"] < r["f1_inviscid_hz"]
        s = r["h0_mm"] * 1e-3 * np.sqrt(PAPER_AIR.density * 2 * np.pi * r["f1_hz"]
                                        / PAPER_AIR.viscosity)
        assert r["shear_wave_number"] == pytest.approx(s, rel=1e-12)
        assert r["quoted_added_mass_kg"] == QUOTED_ADDED_MASS_KG.get(r["h0_mm"])
    f, f_inv = (np.array([r[k] for r in rows]) for k in ("f1_hz", "f1_inviscid_hz"))
    assert np.all(np.diff(f) > 0) and np.all(np.diff([r["xi_pct"] for r in rows]) < 0)
    shift = f_inv / f - 1
    assert np.all(np.diff(shift) < 0)
    mah = np.array([r["added_mass_inviscid_kg"] * r["h0_mm"] for r in rows])
    assert np.ptp(mah) < 0.02 * mah.mean()
    assert np.all(np.diff(mah) > 0)  # f1 rises towards the gap's acoustic modes
    for r, sh in zip(rows[2:], shift[2:], strict=True):  # 20 and 50 mm, s = 48 and 144
        ma, s = r["added_mass_kg"], r["shear_wave_number"]
        pred = ma / (panel_mass() + ma) / (np.sqrt(2) * s)
        assert sh == pytest.approx(pred, rel=0.02)
        assert r["xi_pct"] / 100 == pytest.approx(pred, rel=0.05)
    inv = first_mode(panel_system(10e-3, 8, model="inviscid"))
    assert abs(inv["omega"].imag) < 1e-12 * abs(inv["omega"])
    assert inv["f1_hz"] == pytest.approx(rows[1]["f1_inviscid_hz"], rel=1e-12)


def test_mesh_refinement_rows():
    """Matching refinement 4, 8, 16: the gap error dominates, O(h^2); the DOF count is
    4 (n+1)^2 plate DOFs less 2 x 2 (n+1) on the simply supported sides, plus (n-1)^2
    interior pressures."""
    rows = mesh_refinement((10,), (4, 8, 16))
    assert [r["n_elements"] for r in rows] == [4, 8, 16]
    for r in rows:
        n = r["n_elements"]
        assert r["n_dofs"] == 4 * (n + 1) ** 2 - 4 * (n + 1) + (n - 1) ** 2
        assert r["h0_mm"] == 10
    assert ratio(*rows, "f1_hz") == pytest.approx(4.0, rel=0.1)
    assert rows[2]["f1_hz"] == pytest.approx(mode(16, 16)["f1_hz"], rel=1e-12)


BAD_INPUT = [
    *(pytest.param(lambda bad=bad: panel_system(10e-3, bad), ValueError,
                   r"n_elements must be an integer >= 2 \(elements per side\), got "
                   + re.escape(repr(bad)),
                   id=f"panel_system-n_elements={bad!r}") for bad in (1, 2.0, True)),
    pytest.param(lambda: panel_system(10e-3, 4, gap_elements=0), ValueError,
                 r"gap_elements must be an integer >= 2 \(elements per side\), got 0",
                 id="panel_system-gap_elements=0"),
    pytest.param(lambda: panel_system(-1e-3, 4), ValueError, r"h0 must be > 0 m\b.*got -0\.001",
                 id="panel_system-h0<0"),
    pytest.param(lambda: flexible_panel_sweep((3, 0), 4), ValueError,
                 r"gaps_mm must be gap widths > 0 mm, got \(3, 0\)", id="sweep-zero-gap"),
    pytest.param(lambda: flexible_panel_sweep((), 4), ValueError,
                 r"gaps_mm must be gap widths > 0 mm, got \(\)", id="sweep-no-gaps"),
    pytest.param(lambda: flexible_panel_sweep((3,), 4, progress="print"), TypeError,
                 r"progress must be a callable\(str\) or None, got 'print'",
                 id="sweep-progress-not-callable"),
    pytest.param(lambda: mesh_refinement((3,), (4, 1)), ValueError,
                 r"n_elements must be an integer >= 2 \(elements per side\), got 1",
                 id="mesh_refinement-n=1"),
    pytest.param(lambda: flexible_panel_sweep((3,), 4, model="viscous"), ValueError,
                 r"model must be one of viscothermal, .*got 'viscous'", id="sweep-model"),
    pytest.param(lambda: ascent_pressure_sweep((1e5, -1.0), n_elements=4), ValueError,
                 r"pressures_pa must be pressures > 0 Pa, got \(100000\.0, -1\.0\)",
                 id="ascent-pressure<0"),
    pytest.param(lambda: ascent_pressure_sweep(h0_mm=0.0, n_elements=4), ValueError,
                 r"h0_mm must be a gap width > 0 mm, got 0\.0", id="ascent-h0=0"),
    pytest.param(lambda: ascent_pressure_sweep(temperature=-1.0, n_elements=4), ValueError,
                 r"temperature must be > 0 K", id="ascent-temperature<0"),
]


@pytest.mark.parametrize(("call", "error", "match"), BAD_INPUT)
def test_bad_input_raises_a_clear_error(call, error, match):
    with pytest.raises(error, match=match):
        call()


def test_a_sweep_runs_its_points_on_the_executor_given(recording):
    """Every point of the mesh refinement and of the ascent is submitted to the executor (the
    study's run_point with the point's parameters), and the rows are its results."""
    pool = recording()
    rows = mesh_refinement((10,), (4, 8), executor=pool)
    assert [(c[2]["n_elements"], c[2]["h0_m"]) for c in pool.calls] == [(4, 10e-3), (8, 10e-3)]
    assert rows[1]["f1_hz"] == first_mode(panel_system(10e-3, 8))["f1_hz"]
    pool = recording()
    ascent = ascent_pressure_sweep((101325.0, 300.0), n_elements=4, executor=pool)
    assert [c[2]["pressure_pa"] for c in pool.calls] == [101325.0, 300.0]
    assert ascent_pressure_study().points[-1]["pressure_pa"] == ASCENT_PRESSURES_PA[-1]
    low = panel_system(3e-3, 4, gas=air(300.0))
    assert ascent[1]["f1_hz"] == pytest.approx(first_mode(low)["f1_hz"], rel=1e-12)
    slip = first_mode(low.with_gap_parameters(rarefaction="slip"))
    assert ascent[1]["xi_slip_pct"] == pytest.approx(slip["xi_pct"], rel=1e-12)
    assert ascent[1]["knudsen"] == pytest.approx(air(300.0).mean_free_path() / 3e-3, rel=1e-14)


def test_a_sweep_into_a_results_directory_resumes_without_computing(tmp_path, monkeypatch):
    """The sweep's points are stored in ``out`` as they finish; the same sweep again reads
    them back (the same rows, nothing computed: the first mode is never asked for), and a
    longer one computes only the new gap width."""
    first = flexible_panel_sweep((3, 10), 4, out=tmp_path / "sweep")
    assert len(list((tmp_path / "sweep" / "points").glob("*.json"))) == 2
    asked = []
    real = flexible_panel.first_mode
    monkeypatch.setattr(flexible_panel, "first_mode", lambda s: asked.append(s) or real(s))
    msgs = []
    again = flexible_panel_sweep((3, 10), 4, progress=msgs.append, out=tmp_path / "sweep")
    assert again == first and asked == [] and msgs == []
    more = flexible_panel_sweep((3, 10, 20), 4, progress=msgs.append, out=tmp_path / "sweep")
    assert more[:2] == first and len(asked) == 2  # 20 mm: viscous and inviscid
    assert len(msgs) == 1 and "h0 = 20 mm" in msgs[0]


def test_a_failed_point_fails_the_sweep_naming_it(monkeypatch):
    """A point that fails (here its build) is reported with its parameters, as a StudyError."""
    def broken(params):
        if params["h0_m"] == 10e-3:
            raise RuntimeError("no panel at 10 mm")
        return panel_at(params)

    monkeypatch.setattr(flexible_panel, "panel_at", broken)
    with pytest.raises(StudyError, match=r"1 of 2 points failed:\n.*'h0_m': 0\.01.*"
                                         r"RuntimeError: no panel at 10 mm"):
        flexible_panel_sweep((3, 10), 4)


def test_the_study_of_the_sweep_and_its_task():
    """The study: one point per gap width in SI units, keys that do not change, the task's
    columns: the variant's before the unit."""
    study = flexible_panel_study((3, 10), 4)
    assert study.points == [{"h0_m": 3e-3, "n_elements": 4, "model": "viscothermal"},
                            {"h0_m": 10e-3, "n_elements": 4, "model": "viscothermal"}]
    assert study.keys == flexible_panel_study([3.0, 10.0], 4).keys
    result = FirstMode((("inviscid", {"model": "inviscid"}),))(panel_at(study.points[0]))
    assert list(result.columns) == [
        "n_dofs", "f1_hz", "f1_damped_hz", "xi_pct", "shear_wave_number", "added_mass_kg",
        "f_vacuum_hz", "residual", "f1_inviscid_hz", "f1_damped_inviscid_hz", "xi_inviscid_pct",
        "shear_wave_number_inviscid", "added_mass_inviscid_kg", "f_vacuum_inviscid_hz",
        "residual_inviscid"]
    direct = first_mode(panel_system(3e-3, 4))
    assert result.columns["f1_hz"] == [direct["f1_hz"]]
    assert result.columns["n_dofs"] == [panel_system(3e-3, 4).n]
