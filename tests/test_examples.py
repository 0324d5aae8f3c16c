"""The documented examples run, and their results agree with independent values."""

import dataclasses
import runpy
from pathlib import Path

import numpy as np
import pytest

from skfem_narrowgap.coupled.loads import PointForce
from skfem_narrowgap.coupled.modes import coupled_modes
from skfem_narrowgap.fe.plates.vacuum import vacuum_modes
from skfem_narrowgap.paper.data import FLEXIBLE_PANEL, QUOTED
from skfem_narrowgap.physics.gas import PAPER_AIR, air
from skfem_narrowgap.reference import analytical
from skfem_narrowgap.reference.levy import levy_ss_free_frequencies

pytestmark = pytest.mark.filterwarnings("error::numpy.exceptions.ComplexWarning")

EXAMPLES = Path(__file__).resolve().parents[1] / "docs" / "examples"
#: The paper's generalized added masses of the flexible panel's first mode, kg, by gap in mm.
QUOTED_ADDED_MASS_KG = {10: QUOTED["flexible_added_mass_10mm_kg"],
                        3: QUOTED["flexible_added_mass_3mm_kg"]}


def test_gap_pressure_from_gmsh(tmp_path):
    """The Gmsh panel (0.98 m square, P2) against the Fourier series of the same motion."""
    ns = runpy.run_path(str(EXAMPLES / "gap_pressure_from_gmsh.py"))
    F, M_alpha, _ = analytical.rigid_panel_loads(
        ns["omega"], ns["h0"], 0.49, 0.49, PAPER_AIR, "viscothermal", w=ns["w"],
        alpha=ns["alpha"], beta=ns["beta"])
    assert ns["force"] == pytest.approx(F, rel=1e-4)
    assert ns["moment_alpha"] == pytest.approx(M_alpha, rel=3e-4)
    png = ns["visualize"](tmp_path / "gap.png")
    assert png.exists() and png.stat().st_size > 10_000


def test_mems_squeeze_film(tmp_path):
    """Low frequency: the classical incompressible squeeze-film damping 0.42173 mu L^4/h^3
    (from the torsion constant of a square) in both models; the viscothermal model departs
    from Reynolds once s ~ 1 (inertia)."""
    ns = runpy.run_path(str(EXAMPLES / "mems_squeeze_film.py"))
    c, c0 = ns["damping"], ns["classical_damping"]
    assert c["reynolds"][0] == pytest.approx(c0, rel=1e-4)
    assert c["viscothermal"][0] == pytest.approx(c["reynolds"][0], rel=1e-4)
    s = ns["shear_wave_numbers"]
    i = int((s > 2).argmax())
    assert abs(c["viscothermal"][i] / c["reynolds"][i] - 1) > 0.05
    assert ns["validity"] and "reduced frequency" in ns["validity"][0]
    png = ns["visualize"](tmp_path / "mems.png")
    assert png.exists() and png.stat().st_size > 10_000


def test_mems_figure_shows_the_sign_of_the_stiffness_and_the_rarefaction():
    """The stiffness axis shows the viscothermal film's negative stiffness (a log axis drops
    it) beside the Reynolds gas spring; the damping against pressure, printed, is drawn."""
    import matplotlib

    matplotlib.use("Agg")
    ns = runpy.run_path(str(EXAMPLES / "mems_squeeze_film.py"))
    fig = ns["figure"]()
    (stiff,) = [ax for ax in fig.axes if ax.get_ylabel().startswith("film stiffness")]
    k = ns["stiffness"]
    lo, hi = stiff.get_ylim()
    assert stiff.get_yscale() in ("linear", "symlog") and lo < k["viscothermal"].min() < 0
    assert hi > max(k["viscothermal"].max(), k["reynolds"].max())
    drawn = [np.asarray(line.get_ydata(), dtype=float) for line in stiff.lines]
    assert any(np.array_equal(y, k["viscothermal"]) for y in drawn)
    (rare,) = [ax for ax in fig.axes if "pressure" in ax.get_xlabel()]
    drawn = [np.asarray(line.get_ydata(), dtype=float) for line in rare.lines]
    for c in ns["damping_vs_pressure"].values():
        assert any(np.allclose(y, 1e6 * c, rtol=1e-12) for y in drawn)  # uN s/m


def test_mems_damping_against_pressure_with_the_transition_model():
    """Down to 10 kPa (squeeze number <= 0.34: nearly incompressible) the transition model's
    damping is the no-slip one over Veijola's 1 + 9.638 Kn^1.159; with falling pressure it
    falls monotonically and stays below the no-slip model (which, lower, turns into a gas
    spring: its damping falls too, so the ratio is not monotonic)."""
    ns = runpy.run_path(str(EXAMPLES / "mems_squeeze_film.py"))
    c, kn = ns["damping_vs_pressure"], ns["knudsen"]
    assert ns["pressures"][0] == pytest.approx(101325.0) and ns["pressures"][-1] == 1.0
    ratio = c["transition"] / c["no-slip"]
    assert ratio[:3] == pytest.approx(1 / (1 + 9.638 * kn[:3] ** 1.159), rel=1e-3)
    assert np.all(np.diff(c["transition"]) < 0)
    assert np.all(ratio < 1)


@pytest.mark.slow
def test_panel_with_cutout(tmp_path):
    """A sealed hole removes only its area (0.6 % of the panel): the load stays within 1 % of
    the series for the full rectangle; an open hole relieves the pressure (over 10 % less
    added mass); the O-grid solution is mesh-converged (a finer grid changes it < 1e-3)."""
    ns = runpy.run_path(str(EXAMPLES / "panel_with_cutout.py"))
    z_sealed, z_open, z_series = ns["loads"]["sealed"], ns["loads"]["open"], ns["series_load"]
    assert abs(z_sealed / z_series - 1) < 0.01
    assert ns["added_mass"]["open"] < 0.9 * ns["added_mass"]["sealed"]
    fine = ns["GapFE"](ns["o_grid"](40, 28), ns["ElementQuad2"](), h0=ns["h0"],
                       open=ns["outer"] + ("hole",))
    assert abs(fine.force(ns["omega"], 1.0) / z_open - 1) < 1e-3
    png = ns["visualize"](tmp_path / "cutout.png")
    assert png.exists() and png.stat().st_size > 10_000


def _peak_and_half_power(system, point, f1):
    """Peak frequency (Hz) and half-power damping ratio of the driving-point receptance
    at ``point`` on a fine grid around ``f1`` (a direct harmonic solve per frequency)."""
    f = np.linspace(0.85, 1.15, 151) * f1
    response = system.harmonic_response(f, PointForce(point), plate_points=np.array([point]).T,
                                        fields=False)
    a = np.abs(response.transfer()[:, 0])
    i = int(np.argmax(a))
    band = f[a >= a[i] / np.sqrt(2)]
    return f[i], (band.max() - band.min()) / (2 * f[i])


@pytest.mark.slow
def test_coupled_plate_from_gmsh(tmp_path, paper_panel):
    """The Gmsh panel (Morley plate and P1 gap on 526 triangles) against independent values:
    the plate alone against the exact Levy frequencies; all edges open against a second
    discretization of the same problem (BFS plate, Q1 gap on 16 x 16 rectangles) and the
    paper's 22 kg at 10 mm; sealing an edge removes a pressure release, so the frequencies
    drop and the added mass grows; the receptance, from direct harmonic solves, peaks at
    |omega|/2 pi and its half-power width is 2 xi."""
    ns = runpy.run_path(str(EXAMPLES / "coupled_plate_from_gmsh.py"))
    p = FLEXIBLE_PANEL
    exact, _ = levy_ss_free_frequencies(2 * p["lx"], 2 * p["ly"], p["youngs_modulus"],
                                        p["poisson_ratio"], p["thickness"], p["density"], 3)
    assert ns["vacuum_hz"] == pytest.approx(exact, rel=0.015)
    open_, closed = ns["modes"]["open"], ns["modes"]["closed"]
    bfs = coupled_modes(paper_panel(ns["h0"], 16), 1)
    assert bfs.vacuum_mode[0] == 0  # the first root is the fundamental mode
    assert open_.frequency_hz[0] == pytest.approx(bfs.frequency_hz[0], rel=5e-3)
    assert 100 * open_.damping_ratio[0] == pytest.approx(100 * bfs.damping_ratio[0], rel=0.02)
    assert open_.added_mass[0] == pytest.approx(QUOTED_ADDED_MASS_KG[10], rel=0.05)
    assert np.all(closed.frequency_hz < open_.frequency_hz)
    assert closed.added_mass[0] > 1.5 * open_.added_mass[0]
    for name, m in ns["modes"].items():
        f_peak, xi_half_power = _peak_and_half_power(ns["systems"][name], ns["force_point"],
                                                     m.frequency_hz[0])
        assert f_peak == pytest.approx(m.frequency_hz[0], rel=0.01)
        assert xi_half_power == pytest.approx(m.damping_ratio[0], rel=0.05)
    png = ns["visualize"](tmp_path / "gmsh_panel.png")
    assert png.exists() and png.stat().st_size > 10_000


@pytest.mark.slow
def test_launch_ascent(tmp_path, panel_supports, panel_mass):
    """The flexible panel as the air thins, against independent values: at 1 atm the paper's
    generalized added masses (82 kg at 3 mm, 22 kg at 10 mm; air at 288 K is 2 % denser than
    the paper's); near vacuum (0.01 Pa) the plate alone, undamped; at 100 Pa and 3 mm
    (s = 0.4) the Reynolds equation, the s -> 0 limit; the gas-spring stiffening there stays
    below the sealed-gap isothermal spring p0 A / h0, and the receptance (direct harmonic
    solves) peaks at that stiffened frequency."""
    ns = runpy.run_path(str(EXAMPLES / "launch_ascent.py"))
    res, pressures, T = ns["results"], ns["pressures"], ns["temperature"]
    assert pressures[0] == pytest.approx(101325.0) and pressures[-1] == pytest.approx(100.0)
    for h in (3, 10):
        assert res[h]["added_mass_kg"][0] == pytest.approx(QUOTED_ADDED_MASS_KG[h], rel=0.05)
    plate = ns["systems"][3].plates[0]
    f_vac = vacuum_modes(plate, panel_supports, 1)[0][0]
    for h in (3, 10):
        near_vacuum = coupled_modes(ns["systems"][h].with_gap_parameters(gas=air(1e-2, T)), 1)
        assert near_vacuum.frequency_hz[0] == pytest.approx(f_vac, rel=1e-4)
        assert near_vacuum.damping_ratio[0] < 1e-5
    low = air(pressures[-1], T)
    reynolds = coupled_modes(ns["systems"][3].with_gap_parameters(gas=low, model="reynolds"), 1)
    f1, xi = res[3]["f1_hz"][-1], res[3]["xi"][-1]
    assert f1 == pytest.approx(reynolds.frequency_hz[0], rel=2e-3)
    assert xi == pytest.approx(reynolds.damping_ratio[0], rel=0.05)
    p = FLEXIBLE_PANEL
    area = 4 * p["lx"] * p["ly"]
    stiffening = panel_mass * (2 * np.pi) ** 2 * (f1**2 - f_vac**2)  # N/m, unit RMS mode
    assert 0 < stiffening < low.mean_pressure * area / 3e-3
    f_peak, _ = _peak_and_half_power(ns["systems"][3].with_gap_parameters(gas=low), (0.0, 0.0),
                                     f1)
    assert f_peak == pytest.approx(f1, rel=0.01)
    # the 3 mm mode passes through critical damping; the 10 mm one stays lightly damped
    assert res[3]["overdamped"].any() and not res[10]["overdamped"].any()
    assert np.nanmax(res[3]["xi"]) > 0.8 and np.nanmax(res[10]["xi"]) < 0.05
    assert any("Knudsen" in m for m in res[3]["validity"][-1])
    _check_launch_ascent_with_slip(ns)
    png = ns["visualize"](tmp_path / "ascent.png")
    assert png.exists() and png.stat().st_size > 10_000
    # the slip curves (fewer points) break across the overdamped pressures, not join them
    p, y = ns["_broken"](np.array([1e5, 1e4, 1e3]), [np.array([1.0, 2.0, 3.0])],
                         np.array([5e3]))
    assert np.allclose(p, [1e5, 1e4, np.sqrt(1e7), 1e3]) and np.isnan(y[2])
    assert np.array_equal(y[[0, 1, 3]], [1.0, 2.0, 3.0])


def _check_launch_ascent_with_slip(ns):
    """The ascent with first-order wall slip, against independent limits.

    On the pad (Kn ~ 1e-5) slip changes the mode by less than 6 Kn: the largest relative
    change first-order slip makes to the flow resistance is Burgdorfer's factor 1 + 6 Kn
    (Reynolds limit; less where inertia dominates). At 100 Pa and 3 mm (s = 0.4, Kn = 0.022,
    still the slip-flow regime) the viscothermal model with slip must give what the no-slip
    Reynolds equation with Burgdorfer's effective viscosity mu / (1 + 6 Kn) gives
    (J. Basic Eng. 81 (1959) 94: the Reynolds equation's first-order slip, a separate code
    path: a plain gas with a smaller viscosity). Compared as ratios slip / no-slip, in which
    the O(s^2) difference of the two models (1.8 % in the damping here, checked above to 5 %)
    cancels to first order: what is left is of the order of that difference times the slip
    effect, 0.018 x 0.08 = 1.4e-3 in the damping, plus the temperature jump (in the
    viscothermal model only); bound 5e-3, against a slip effect of +8 %. In the gas-spring
    regime the viscous part of the damping goes like 1 / mu_eff, so slip *raises* it."""
    res, slip, T = ns["results"], ns["slip_results"], ns["temperature"]
    assert ns["slip_pressures"][0] == pytest.approx(101325.0)
    assert ns["slip_pressures"][-1] == pytest.approx(100.0)
    for h in (3, 10):
        kn = res[h]["knudsen"][0]
        assert kn < 1e-4 and not slip[h]["overdamped"][0]
        assert abs(slip[h]["f1_hz"][0] / res[h]["f1_hz"][0] - 1) < 6 * kn
        assert abs(slip[h]["xi"][0] / res[h]["xi"][0] - 1) < 6 * kn
    low = air(ns["slip_pressures"][-1], T)
    kn = slip[3]["knudsen"][-1]
    assert kn == pytest.approx(low.mean_free_path() / 3e-3) and 0.01 < kn < 0.1
    burgdorfer = dataclasses.replace(low, viscosity=low.viscosity / (1 + 6 * kn))
    system = ns["systems"][3]
    r0 = coupled_modes(system.with_gap_parameters(gas=low, model="reynolds"), 1)
    r1 = coupled_modes(system.with_gap_parameters(gas=burgdorfer, model="reynolds"), 1)
    f_ratio = slip[3]["f1_hz"][-1] / res[3]["f1_hz"][-1]
    xi_ratio = slip[3]["xi"][-1] / res[3]["xi"][-1]
    assert xi_ratio > 1.05  # slip raises the gas spring's damping
    assert f_ratio == pytest.approx(r1.frequency_hz[0] / r0.frequency_hz[0], rel=2e-4)
    assert xi_ratio == pytest.approx(r1.damping_ratio[0] / r0.damping_ratio[0], rel=5e-3)


@pytest.mark.slow
def test_stowed_wing(tmp_path):
    """The three-panel wing under GEVS random vibration and 140 dB noise, against
    independent values. In vacuum the identical panels on rigid hold-downs move as one
    (gaps 1 and 2 do not close, to the sampler's relative floor 1e-7), and the inner gap's
    closure is Miles' equation for the first vacuum mode (29.8 Hz, Q = 1 / eta, its
    participation factor and shape at the centre from the plate's own vacuum modes; the next
    symmetric mode adds 1e-6). Miles assumes a flat ASD across the half-power band, where
    GEVS rises at +6 dB/oct, and viscous damping, where the loss factor is hysteretic: both
    O(zeta) = O(eta / 2), so within 2 zeta = 2 % (measured -0.4 %). The air couples and
    damps the stack: every closure falls below the vacuum one, and inviscid air (no damping)
    closes every gap more than viscous air."""
    ns = runpy.run_path(str(EXAMPLES / "stowed_wing.py"))
    res, gaps = ns["results"], list(ns["GAPS"])
    vac = res["vacuum"]["vibration"]
    # identical panels: their w differ by round-off, which the sampler's relative floor
    # (1e-7 of the outputs, 10 x the sweep's tolerance) sets to zero -- so this checks that
    # the panels agree to 1e-7, not to the 1e-12 written here
    assert vac.rms["gap 1"][0] < 1e-12 * vac.rms["gap 0"][0]
    assert vac.rms["gap 2"][0] < 1e-12 * vac.rms["gap 0"][0]
    plate = ns["panels"][0]
    f, phi = vacuum_modes(plate, plate.dofs_for({}, ns["CORNERS"]), 1)
    r = np.zeros(plate.ndofs)
    r[plate.w_dofs] = 1.0
    gamma = phi[:, 0] @ (plate.mass() @ r)
    shape = (plate.probes(ns["CENTRE"]) @ phi[:, 0])[0]
    g = 9.80665
    asd = ns["GEVS_COMPONENT_QUALIFICATION"].asd(f)[0]
    miles = abs(gamma * shape) * np.sqrt(np.pi / 2 * f[0] / ns["LOSS_FACTOR"] * asd) * g \
        / (2 * np.pi * f[0]) ** 2
    assert vac.rms["gap 0"][0] == pytest.approx(miles, rel=2 * ns["LOSS_FACTOR"] / 2)
    for load in ("vibration", "noise"):
        air, inviscid = res["viscothermal air"][load], res["inviscid air"][load]
        for gap in gaps:
            assert air.closure(gap)[0] < inviscid.closure(gap)[0]
    for gap in gaps:
        assert res["viscothermal air"]["vibration"].closure(gap)[0] < vac.closure("gap 0")[0]
    files = ns["write_outputs"](tmp_path)
    assert files[0].suffix == ".json" and len(files) == 7
    assert all(p.stat().st_size > 10_000 for p in files[1:])
