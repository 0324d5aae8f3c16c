"""`narrowgap reproduce` end to end (small sweeps): the outputs, the report, and that no result
is ever lost or mixed.

One real reproduction runs per module (fixture ``computed``), its studies seen on their way
through ``run_study``; the tests of the output directory replay its results through
:func:`run` with :func:`compute` replaced (``replay``), so that each costs the writing only.
"""

import contextlib
import copy
import csv
import dataclasses
import json
import math
import os
import re
import shutil
import tempfile
import threading
import time

import numpy as np
import pytest

from skfem_narrowgap.cli import main
from skfem_narrowgap.coupled.modes import coupled_modes
from skfem_narrowgap.paper import (
    experiments,
    figures,
    flexible_panel,
    outer_air,
    reproduce,
    stages,
    validation,
)
from skfem_narrowgap.paper.data import (
    FLEXIBLE_PANEL,
    ROTATING_PANEL,
    TABLE_I,
    TABLE_II,
    TRANSLATING_PANEL,
)
from skfem_narrowgap.paper.flexible_panel import panel_mass, panel_system
from skfem_narrowgap.paper.output_directory import MANIFEST, OutputDirectoryError
from skfem_narrowgap.paper.reproduce import run
from skfem_narrowgap.physics.gas import air
from skfem_narrowgap.reference.rigid import RigidPanel

DATA_FILES = {"results.json", "report.md", "table1.csv", "table2.csv", "table3.csv",
              "flexible_panel.csv", "validation_translating.csv", "validation_rotating.csv"}


#: The studies of a reproduction with n_sweep = 4 (name: points): the flexible panel's 11 gap
#: widths, 4 pressures, 2 meshes x 2 gaps; the model curves' 4 gaps, viscous and inviscid.
STUDIES = {"flexible panel": 11, "flexible panel, ascent": 4,
           "flexible panel, mesh refinement": 4,
           **{f"{kind} panel{inv}": 4 for kind in ("translating", "rotating")
              for inv in ("", ", inviscid")}}
#: The studies run in this process beside the tables: the validation, one point per rig.
MAIN_STUDIES = {"validation: each rig calibrated on its widest gap": 2}


@pytest.fixture(scope="module")
def computed(tmp_path_factory):
    """One real reproduction: (its directory, the results of the computation, the progress
    messages, {study name: its StudyResult} of the studies run through ``run_study``)."""
    out = tmp_path_factory.mktemp("parent") / "reproduction"
    captured, messages, studies = [], [], {}
    real = reproduce.compute

    def spy(*args, **kwargs):
        results = real(*args, **kwargs)
        captured.append(copy.deepcopy(results))
        return results

    def study_spy(real_run):
        def run_study(study, *args, **kwargs):
            studies[study.name] = result = real_run(study, *args, **kwargs)
            return result
        return run_study

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(reproduce, "compute", spy)
        for module in (flexible_panel, experiments, validation):
            mp.setattr(module, "run_study", study_spy(module.run_study))
        run(out, progress=messages.append, n_sweep=4, workers=1)
    return out, captured[0], messages, studies


@pytest.fixture(scope="module")
def reproduction(computed):
    return computed[0]


@pytest.fixture
def replay(computed, monkeypatch):
    """Make :func:`run` replay the module's results instead of computing them; returns a
    function to change them first."""
    results = {"value": computed[1]}

    def fake_compute(n_sweep, progress, workers=None):
        return copy.deepcopy(results["value"])

    monkeypatch.setattr(reproduce, "compute", fake_compute)

    def change(fn):
        r = copy.deepcopy(computed[1])
        fn(r)
        results["value"] = r

    return change


@pytest.fixture
def no_figures(monkeypatch):
    """As without matplotlib: no figures (fast)."""
    monkeypatch.setattr(figures, "pyplot", lambda: None)


def snapshot(d):
    """{name: bytes} of every file in ``d``."""
    return {p.name: p.read_bytes() for p in sorted(d.iterdir())}


def leftovers(parent):
    """Temporary directories of a reproduction left in ``parent``."""
    return [p.name for p in parent.iterdir() if ".tmp-" in p.name]


def previous_run(reproduction, tmp_path):
    """A copy of the module's reproduction as the previous outputs in tmp_path/out."""
    out = tmp_path / "out"
    shutil.copytree(reproduction, out)
    return out


# -- the outputs -----------------------------------------------------------------------------
@pytest.mark.slow
def test_outputs_written(reproduction):
    data = json.loads((reproduction / "results.json").read_text())
    for key in ("table1", "table2", "table3", "figure3", "summary", "figures_5_6",
                "figures_8_9"):
        assert key in data
    row = data["table1"][-1]
    for key in ("h0_mm", "f_measured_hz", "xi_measured_pct", "f_phase_hz", "f_eig_hz",
                "xi_eig_pct", "f_inviscid_hz", "shear_wave_number", "added_mass_kg",
                "f_phase_fe_hz", "f_eig_fe_hz", "xi_eig_fe_pct"):
        assert key in row
    assert "added_inertia_kgm2" in data["table2"][0]
    for name in ("report.md", "table1.csv", "table2.csv", "fig3_velocity_profiles.png",
                 "fig5_translating_frequency.png", "fig9_rotating_damping.png"):
        assert (reproduction / name).stat().st_size > 0
    report = (reproduction / "report.md").read_text()
    assert report.index("## Summary") < report.index("## Table I")


def test_manifest_lists_exactly_the_files_written(reproduction):
    manifest = json.loads((reproduction / MANIFEST).read_text())
    assert manifest["written_by"].startswith("skfem-narrowgap reproduce")
    names = {p.name for p in reproduction.iterdir()}
    assert set(manifest["files"]) == names
    assert DATA_FILES | {MANIFEST} <= names
    assert len([n for n in names if n.endswith(".png")]) == len(figures.FIGURE_FILES) == 11
    assert leftovers(reproduction.parent) == []


def test_table3_in_results(reproduction):
    data = json.loads((reproduction / "results.json").read_text())
    rows = data["table3"]
    assert [r["mode"] for r in rows] == [1, 2, 3, 4]
    for r in rows:
        for key in ("mode", "blevins_hz", "b2000_hz", "fe_hz", "exact_hz"):
            assert key in r
        # the 16 x 16 BFS mesh against the independent Levy solution
        assert abs(r["fe_hz"] / r["exact_hz"] - 1) < 1e-4


def test_flexible_panel_in_results(reproduction):
    """Section 4.4 in the reproduction: the issue's keys for every gap of figures 11-13, the
    figures, and the paper's quoted generalized added masses (22 kg at 10 mm, 82 kg at 3 mm)."""
    data = json.loads((reproduction / "results.json").read_text())
    rows = data["flexible_panel"]
    assert [r["h0_mm"] for r in rows] == [2, 3, 4, 5, 6, 8, 10, 15, 20, 30, 50]
    for r in rows:
        for key in ("h0_mm", "f1_hz", "xi_pct", "f1_inviscid_hz", "shear_wave_number",
                    "added_mass_kg"):
            assert isinstance(r[key], float)
        # the air lowers the frequency below the vacuum one (Table III mode 1)
        assert r["f1_hz"] < data["table3"][0]["exact_hz"]
    by_gap = {r["h0_mm"]: r for r in rows}
    assert by_gap[10]["added_mass_kg"] == pytest.approx(22, rel=0.03)
    assert by_gap[3]["added_mass_kg"] == pytest.approx(82, rel=0.03)
    quantities = [s["quantity"] for s in data["summary"]]
    assert any("added mass at 10 mm" in q for q in quantities)
    for name in ("fig11_flexible_frequency.png", "fig12_flexible_damping.png",
                 "fig13_flexible_shear_wave_number.png", "flexible_panel.csv"):
        assert (reproduction / name).stat().st_size > 0
    assert "## Flexible solar panel" in (reproduction / "report.md").read_text()


def test_launch_ascent_in_results(reproduction):
    """The launch-ascent rows (3 mm, 1 atm to 100 Pa, with and without slip) against
    independent values: Kn = l / h0 with l proportional to 1 / p0; on the pad the paper's 82 kg
    (air at 288 K is 2 % denser than the paper's: 5 %) and slip changing the mode by less than
    Burgdorfer's 6 Kn; at 100 Pa a gas spring (f1 above the vacuum frequency, below the sealed
    isothermal spring p0 A / h0) whose slip / no-slip ratios are those of the no-slip Reynolds
    equation with mu / (1 + 6 Kn) (Burgdorfer, J. Basic Eng. 81 (1959) 94; s = 0.4: the
    ratios agree to the O(s^2) model difference times the slip effect, bound 5e-3 in the
    damping against a slip effect of +8 %, 2e-4 in f1; as in tests/test_examples.py)."""
    data = json.loads((reproduction / "results.json").read_text())
    rows = data["launch_ascent"]
    assert [r["p0_pa"] for r in rows] == [101325.0, 10000.0, 300.0, 100.0]
    pad, top = rows[0], rows[-1]
    for r in rows:
        assert r["h0_mm"] == 3.0
        assert r["knudsen"] * r["p0_pa"] == pytest.approx(pad["knudsen"] * pad["p0_pa"],
                                                          rel=1e-12)
    assert pad["added_mass_kg"] == pytest.approx(82, rel=0.05)
    assert abs(pad["f1_slip_hz"] / pad["f1_hz"] - 1) < 6 * pad["knudsen"]
    assert abs(pad["xi_slip_pct"] / pad["xi_pct"] - 1) < 6 * pad["knudsen"]
    f_vac = data["table3"][0]["fe_hz"]
    p = FLEXIBLE_PANEL
    area = 4 * p["lx"] * p["ly"]
    spring = top["p0_pa"] * area / 3e-3  # N/m, the sealed isothermal gap
    assert f_vac < top["f1_hz"] < math.sqrt(f_vac**2 + spring / panel_mass() / (2 * math.pi)**2)
    low = air(top["p0_pa"])
    assert top["knudsen"] == pytest.approx(low.mean_free_path() / 3e-3, rel=1e-12)
    burgdorfer = dataclasses.replace(low, viscosity=low.viscosity / (1 + 6 * top["knudsen"]))
    system = panel_system(3e-3, 16, gas=low, model="reynolds")
    r0, r1 = coupled_modes(system, 1), coupled_modes(system.with_gap_parameters(gas=burgdorfer),
                                                     1)
    assert top["xi_slip_pct"] > 1.05 * top["xi_pct"]
    assert top["f1_slip_hz"] / top["f1_hz"] == pytest.approx(
        r1.frequency_hz[0] / r0.frequency_hz[0], rel=2e-4)
    assert top["xi_slip_pct"] / top["xi_pct"] == pytest.approx(
        r1.damping_ratio[0] / r0.damping_ratio[0], rel=5e-3)
    report = (reproduction / "report.md").read_text()
    assert "## Launch ascent" in report and "slip changes f1 by" in report


# -- the validation (issue 25) -----------------------------------------------------------------
def _calibrated(mass, load, f_hz):
    """The stiffness that puts RigidPanel's phase resonance (brentq on Re D) at ``f_hz``,
    found by brentq on the stiffness: independent of the validation's closed form."""
    from scipy.optimize import brentq

    def miss(k):
        return RigidPanel(mass, k, load).phase_resonance() / (2 * math.pi) - f_hz
    k0 = mass * (2 * math.pi * f_hz) ** 2
    return brentq(miss, 0.5 * k0, 4 * k0, xtol=1e-14 * k0, rtol=1e-14)


def _check_rows(rows, mass, stiffness, loads):
    """Each row's prediction is RigidPanel's phase resonance and eigenvalue at the
    stiffness; its residuals are against the measured values."""
    for row in rows:
        panel = RigidPanel(mass, stiffness, loads(row["h0_mm"]))
        we = panel.eigenfrequency()
        assert row["f_hz"] == pytest.approx(panel.phase_resonance() / (2 * math.pi), rel=1e-10)
        assert row["xi_pct"] == pytest.approx(100 * we.imag / abs(we), rel=1e-8)
        assert row["f_residual_pct"] == pytest.approx(
            100 * (row["f_hz"] / row["f_measured_hz"] - 1), abs=1e-12)
        assert row["xi_residual_pct"] == pytest.approx(
            100 * (row["xi_pct"] / row["xi_measured_pct"] - 1), abs=1e-12)


@pytest.mark.filterwarnings("ignore::skfem_narrowgap._checks.ModelValidityWarning")
@pytest.mark.parametrize("kind", ["translating", "rotating"])
@pytest.mark.slow
def test_validation_predictions_are_the_model_at_the_calibrated_suspension(computed, kind):
    """The paper's model: the calibrated stiffness puts the widest gap's phase resonance on
    the measurement (brentq on K against the closed form, 1e-9), and every predicted
    frequency and damping ratio is RigidPanel's at that stiffness (brentq and the
    continuation against the secant method)."""
    val = computed[1]["validation"][kind]
    rows = [r for r in val["rows"] if r["model"] == "paper"]
    measured, panel = ((TABLE_I, experiments.translating_panel) if kind == "translating"
                       else (TABLE_II, experiments.rotating_panel))
    h_c, f_c, _ = max(measured)
    assert val["calibration_h0_mm"] == h_c and [r["calibration"] for r in rows] == [
        h == h_c for h, _, _ in measured]

    def loads(h_mm):
        return panel(1e-3 * h_mm).gap_load
    k = _calibrated(val["mass"], loads(h_c), f_c)
    assert val["models"]["paper"]["stiffness"] == pytest.approx(k, rel=1e-9)
    assert val["models"]["paper"]["f_vacuum_hz"] == pytest.approx(
        math.sqrt(k / val["mass"]) / (2 * math.pi), rel=1e-9)
    assert [(r["h0_mm"], r["f_measured_hz"], r["xi_measured_pct"]) for r in rows] == [
        (float(h), f, x) for h, f, x in measured]
    _check_rows(rows, val["mass"], k, loads)


@pytest.mark.filterwarnings("ignore::skfem_narrowgap._checks.ModelValidityWarning")
def test_validation_with_the_outer_air_is_the_model_at_its_calibration(computed):
    """The translating rig with the unbaffled face and the end correction, the loads built
    here (the finite element gap with Veijola's edges, the free plate's half): calibration
    and the predictions at 15 and 3 mm."""
    val = computed[1]["validation"]["translating"]
    fe = experiments.fe_gap_load_factory("translating", end_correction=True,
                                         **outer_air.END_CORRECTION_GAP)
    free = outer_air.panel_free_radiation("translating")

    def loads(h_mm):
        lengthened = fe(1e-3 * h_mm, "viscothermal")
        return lambda w: lengthened(w) + free.load(w)
    k = _calibrated(val["mass"], loads(50.0), 7.574)
    assert val["models"]["both_unbaffled"]["stiffness"] == pytest.approx(k, rel=1e-9)
    _check_rows([r for r in val["rows"] if r["model"] == "both_unbaffled"
                 and r["h0_mm"] in (15.0, 3.0)], val["mass"], k, loads)


def test_validation_in_the_report_and_csv(reproduction):
    """The section with the calibrated vacuum frequencies and the three verdicts; the CSV
    holds the rows of results.json; the issue's check: 8.68 Hz, -3.7 ... +0.6 %."""
    data = json.loads((reproduction / "results.json").read_text())["validation"]
    report = (reproduction / "report.md").read_text()
    section = report[report.index("## Validation"):report.index("## Table III")]
    for words in ("What the experiments confirm", "What they cannot tell apart",
                  "What remains", "calibrated f_vac (Hz)", "| 8.684 |"):
        assert words in section
    assert "-3.7 to +0.6 %" in section
    with (reproduction / "validation_rotating.csv").open() as f:
        table = list(csv.DictReader(f))
    assert [float(r["f_hz"]) for r in table] == [r["f_hz"] for r in data["rotating"]["rows"]]
    assert {r["model"] for r in table} == {"paper", "both", "both_unbaffled"}


@pytest.mark.filterwarnings("ignore::skfem_narrowgap._checks.ModelValidityWarning")
@pytest.mark.slow
def test_the_paper_numbers_stay(computed):
    """The paper's data and the default tables are untouched by the validation: Tables I
    and II as transcribed, the stated suspensions, the model rows at the stated springs."""
    results = computed[1]
    assert TABLE_I[0] == (50, 7.574, 0.29) and TABLE_II[-1] == (3, 1.421, 49.0)
    assert TRANSLATING_PANEL.stiffness == 8 * 1178.0 and ROTATING_PANEL.f_vacuum_hz == 2.96
    row = {r["h0_mm"]: r for r in results["table1"]}[3.0]
    assert row["f_phase_hz"] == pytest.approx(
        experiments.translating_panel(3e-3).phase_resonance() / (2 * math.pi), rel=1e-12)
    shared = results["outer_air"]["table1"]
    alone = outer_air.outer_air_table("translating", paper_rows=results["table1"])
    assert alone == shared


def test_progress_one_report_per_stage_and_per_mesh(computed):
    messages = computed[2]
    stages = [m for m in messages if m.startswith("stage ")]
    assert [m.split(":")[0] for m in stages] == [f"stage {i}/7" for i in range(1, 8)]
    assert "mesh convergence" in stages[4]
    i5, i6 = messages.index(stages[4]), messages.index(stages[5])
    steps = [m for m in messages[i5:i6] if m.startswith("mesh convergence: n = ")]
    assert [m.split(" done")[0] for m in steps] == ["mesh convergence: n = 16",
                                                   "mesh convergence: n = 32"]
    assert "(2/2)" in steps[1]


def _differences(a, b, path="results") -> list[str]:
    """Where the nested dicts, lists and arrays ``a`` and ``b`` differ (exactly), but for
    the wall times (keys ``seconds``)."""
    if isinstance(a, dict) and isinstance(b, dict):
        if list(a) != list(b):
            return [f"{path}: keys {list(a)} != {list(b)}"]
        return [d for k in a if k != "seconds" for d in _differences(a[k], b[k], f"{path}.{k}")]
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        if len(a) != len(b):
            return [f"{path}: lengths {len(a)} != {len(b)}"]
        return [d for i, (u, v) in enumerate(zip(a, b, strict=True))
                for d in _differences(u, v, f"{path}[{i}]")]
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return [] if np.array_equal(a, b, equal_nan=True) else [f"{path}: arrays differ"]
    same = a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a)
                      and math.isnan(b))
    return [] if same else [f"{path}: {a!r} != {b!r}"]


def test_the_sweeps_are_studies_run_by_run_study(computed):
    """Every sweep of the reproduction (the flexible panel's gap widths, pressures and meshes;
    the model curves) is a study computed point by point by ``run_study``, and its rows are
    the study's table: the flexible panel's f1 and the curves' phase resonances."""
    results, studies = computed[1], computed[3]
    assert {name: len(r.records) for name, r in studies.items()} == {**STUDIES,
                                                                     **MAIN_STUDIES}
    assert all(r.ok and r.computed == len(r.records) for r in studies.values())
    table = studies["flexible panel"].table
    assert table.column("f1_hz").tolist() == [r["f1_hz"] for r in results["flexible_panel"]]
    assert table.column("h0_m").tolist() == [1e-3 * r["h0_mm"]
                                             for r in results["flexible_panel"]]
    curves = studies["rotating panel"].table
    assert curves.column("f_phase_hz").tolist() == results["figures_8_9"]["f_phase_hz"]
    inviscid = studies["translating panel, inviscid"].table
    assert inviscid.column("f_phase_hz").tolist() == results["figures_5_6"]["f_inviscid_hz"]


class _Submitted(list):
    """The names of the functions submitted to a pool, and (``futures``) their futures."""

    def __init__(self):
        super().__init__()
        self.futures = []


@pytest.fixture
def submitted(monkeypatch):
    """The names of the functions submitted to the reproduction's worker pool (and their
    futures, ``.futures``)."""
    names, real = _Submitted(), stages.process_pool

    @contextlib.contextmanager
    def pool_spy(workers):
        with real(workers) as pool:
            submit = pool.submit

            def recording(fn, *args, **kwargs):
                names.append(fn.__name__)
                names.futures.append(submit(fn, *args, **kwargs))
                return names.futures[-1]

            pool.submit = recording
            yield pool

    monkeypatch.setattr(stages, "process_pool", pool_spy)
    return names


@pytest.mark.slow
def test_the_worker_process_gives_the_same_numbers_and_report_every_stage(computed,
                                                                           submitted):
    """workers=2 (the sweeps on a worker process of the study layer: every point of their
    studies through its pool) against the serial run of the module: every number equal, the
    keys in the same order; every stage reported."""
    messages = []
    parallel = reproduce.compute(4, messages.append, workers=2)
    serial = computed[1]
    assert _differences(parallel, serial) == []
    stages_seen = sorted(int(m.split("/")[0].removeprefix("stage ")) for m in messages
                         if m.startswith("stage "))
    assert stages_seen == [1, 2, 3, 4, 5, 6]  # the 7th, the writing, is run()'s
    assert submitted == ["run_point"] * sum(STUDIES.values())
    assert any(m.startswith("mesh convergence: n = 32 done (2/2)") for m in messages)


@pytest.mark.slow
@pytest.mark.parametrize("worker_idle", [False, True])
def test_the_worker_process_draws_the_sweeps_figures_as_this_one_would(computed, submitted,
                                                                      monkeypatch, tmp_path,
                                                                      worker_idle):
    """With ``render_figures`` (as run() sets it), workers=2 has the worker process draw the
    figures of the sweeps once they are done and the validation's once it is computed, and
    the outer air's this one while the worker runs, or the worker if it is idle when the
    tables are done: the same PNG bytes and captions as the serial run of the module drew
    here, in the report's order; write_figures then draws none and lists all in that order
    (the module's results replayed: the stages are not computed again)."""
    out_dir, serial = computed[0], computed[1]
    sweeps = {k: serial[k] for k in ("flexible_panel", "launch_ascent", "flexible_refinement",
                                     "figure3", "figures_5_6", "figures_8_9")}
    monkeypatch.setattr(stages, "_sweeps", lambda n, st, executor: copy.deepcopy(sweeps))
    def tables(results, st, validated):
        results.update({k: copy.deepcopy(v) for k, v in serial.items() if k not in sweeps
                        and k not in ("meta", "summary")})
        validated(results)
        # idle: the tables end after the worker's figures (the sweeps' and the validation's)
        deadline = time.monotonic() + 300
        while worker_idle and not (len(submitted.futures) == 2 and
                                   all(f.done() for f in submitted.futures)):
            assert time.monotonic() < deadline, "the worker's figures took 5 minutes"
            time.sleep(0.05)

    monkeypatch.setattr(stages, "_tables", tables)
    progress = stages.Stages(False, len(stages.STAGES) - 1)
    progress.render_figures = True
    results = reproduce.compute(4, progress, workers=2)
    assert sorted(submitted) == ["render_sweep_figures"] + ["render_table_figures"] * (
        2 if worker_idle else 1)
    rendered = progress.rendered_figures
    assert list(rendered) == list(figures.FIGURE_FILES)
    report = (out_dir / "report.md").read_text()
    for name, (png, caption) in rendered.items():
        assert png == (out_dir / name).read_bytes()
        assert f"![{name}]({name})\n\n*{caption}*" in report
    monkeypatch.setattr(figures, "pyplot", lambda: pytest.fail("a figure drawn again"))
    written = figures.write_figures(tmp_path, results, print, rendered)
    assert [name for name, _ in written] == list(figures.FIGURE_FILES)
    for name in figures.FIGURE_FILES:
        assert (tmp_path / name).read_bytes() == (out_dir / name).read_bytes()


def test_an_error_here_ends_the_worker_process_part(monkeypatch):
    """With workers=2, an error in this process's stages ends the run with that error: the
    worker pool is shut down (the points not started cancelled) and the sweeps' thread is
    joined, none left running."""
    def failing(*args, **kwargs):
        raise RuntimeError("Table I failed")

    monkeypatch.setattr(stages, "table1", failing)
    with pytest.raises(RuntimeError, match="Table I failed"):
        reproduce.compute(4, False, workers=2)
    assert [t.name for t in threading.enumerate() if t.name.startswith("narrowgap")] == []


@pytest.mark.parametrize("workers", [0, 3, True, 1.5])
def test_workers_must_be_one_or_two(workers):
    with pytest.raises(ValueError, match="workers must be 1 or 2"):
        reproduce.compute(4, False, workers=workers)


def test_progress_lines_in_a_log(reproduction, tmp_path, replay, no_figures, capsys):
    run(tmp_path / "out", progress=True, n_sweep=4)
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith("narrowgap reproduce: stage 7/7: figures, CSV, JSON and "
                             "report.md (")
    assert "matplotlib is not installed: figures skipped" in err[1]
    assert re.fullmatch(r"narrowgap reproduce: 7/7, \d+\.\d s", err[2])
    assert err[3].startswith(f"narrowgap reproduce: wrote {tmp_path / 'out' / 'report.md'}")
    assert len(err) == 4
    run(tmp_path / "quiet", progress=False, n_sweep=4)
    assert capsys.readouterr().err == ""


# -- the report ------------------------------------------------------------------------------
def table_cells(report):
    """Every cell of the Markdown tables of ``report`` that is a number."""
    cells = []
    for line in report.splitlines():
        if line.startswith("| ") and not line.startswith("|---"):
            for c in line.strip("| ").split(" | "):
                if re.fullmatch(r"-?\d+(\.\d+)?(e[-+]\d+)?", c):
                    cells.append(c)
    return cells


def significant_digits(cell):
    mantissa = cell.lstrip("-").split("e")[0].replace(".", "").lstrip("0")
    return len(mantissa.rstrip("0")) if "." not in cell else len(mantissa)


def test_report_tables_have_at_most_four_significant_digits(reproduction):
    report = (reproduction / "report.md").read_text()
    cells = table_cells(report)
    assert len(cells) > 300
    too_long = [c for c in cells if significant_digits(c) > 4 and not c.isdigit()]
    assert too_long == []
    # the numbers themselves (model: 15.524 kg, 3.6376 Hz; the paper: 20 kg, 3.223 Hz)
    assert ("| Table I added mass at 3 mm (kg) | 20 | quoted in the text (section 3.1) | "
            "15.52 | -22.4 |") in report
    assert re.search(r"\| 3 \| 3\.223 \| 3\.638 \| 12\.9 \|", report)


def test_report_says_which_differences_are_expected(reproduction):
    report = (reproduction / "report.md").read_text()
    note = report[report.index("## Summary"):report.index("## Definitions")]
    assert "Which differences are expected" in note
    assert "fair" in note
    # Table I: the model's phase resonance 8.1-12.9 % above the measured, damping 0.63-0.93
    assert "8.1 to 12.9 % above the measured" in note
    assert "0.63 to 0.93 times the measured" in note
    # the paper's 20 kg is what the measured 3.223 Hz gives: K / omega^2 - m, from the data
    e = TRANSLATING_PANEL
    m_meas = e.n_springs * e.spring_stiffness / (2 * math.pi * 3.223) ** 2 - e.mass
    assert m_meas == pytest.approx(20.46, abs=0.01)
    assert f"{m_meas:.1f} kg" in note and "15.5 kg" in note
    # rotating panel: the stated springs give 10.4 Hz, not the stated 2.96 Hz
    r = ROTATING_PANEL
    f_springs = math.sqrt(r.n_springs * r.spring_stiffness * r.spring_arm**2
                          / r.inertia) / (2 * math.pi)
    assert f_springs == pytest.approx(10.37, abs=0.01)
    assert "10.4 Hz, not the stated 2.96 Hz" in note
    assert "docs/corrections.rst item 4" in note and "README" not in note


def test_report_has_a_caption_under_every_figure(reproduction):
    report = (reproduction / "report.md").read_text()
    shown = re.findall(r"!\[(.+?)\]\((.+?)\)\n\n\*(.+?)\*\n", report)
    assert [f[0] for f in shown] == list(figures.FIGURE_FILES)
    captions = {name: caption for name, _, caption in shown}
    assert "overdamped" in captions["fig9_rotating_damping.png"]
    assert "100 %" in captions["fig9_rotating_damping.png"]
    assert "not drawn separately" in captions["fig5_translating_frequency.png"]


@pytest.fixture
def drawn(monkeypatch):
    """The curves of each figure saved: {file name: [(label, x, y), ...]}."""
    import matplotlib.figure

    curves = {}
    save = matplotlib.figure.Figure.savefig

    def recording(fig, fname, *args, **kwargs):
        curves[os.path.basename(fname)] = [
            (ln.get_label(), np.asarray(ln.get_xdata(), float),
             np.asarray(ln.get_ydata(), float)) for ax in fig.axes for ln in ax.get_lines()]
        return save(fig, fname, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", recording)
    return curves


@pytest.mark.slow
def test_no_two_model_curves_coincide(tmp_path, replay, drawn):
    """Figures 5, 6, 8, 9 drew two model curves within 0.5-2 % of each other (phase resonance
    and |complex eigenfrequency|; the two damping definitions) under two legend entries."""
    run(tmp_path / "out", progress=False, n_sweep=4)
    for name in ("fig5_translating_frequency.png", "fig6_translating_damping.png",
                 "fig8_rotating_frequency.png", "fig9_rotating_damping.png"):
        lines = [c for c in drawn[name] if len(c[1]) > 2 and not np.all(c[2] == c[2][0])]
        for i, (la, xa, ya) in enumerate(lines):
            for lb, xb, yb in lines[i + 1:]:
                if xa.shape == xb.shape and np.array_equal(xa, xb):
                    ok = np.isfinite(ya) & np.isfinite(yb)
                    assert np.max(np.abs(ya[ok] / yb[ok] - 1)) > 0.02, (name, la, lb)


@pytest.mark.slow
def test_damping_above_100_percent_is_labelled_overdamped(tmp_path, replay, drawn):
    run(tmp_path / "out", progress=False, n_sweep=4)
    for label, _, y in drawn["fig9_rotating_damping.png"]:
        if np.nanmax(y) > 100:
            assert "overdamped" in label and "100 %" in label


# -- the output directory: nothing lost, nothing mixed -----------------------------------------
def test_a_directory_with_other_files_is_refused_before_computing(tmp_path, monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("my notes")
    (out / "results.json").write_text("{}")

    def must_not_run(*args, **kwargs):
        raise AssertionError("computed although the directory is refused")

    monkeypatch.setattr(reproduce, "compute", must_not_run)
    with pytest.raises(OutputDirectoryError, match=r"holds files that no reproduction wrote "
                                                   r"\(notes\.txt, results\.json\).*"
                                                   r"overwrite=True") as e:
        run(out, progress=False)
    assert e.value.foreign == ["notes.txt", "results.json"]
    assert snapshot(out) == {"notes.txt": b"my notes", "results.json": b"{}"}
    assert leftovers(tmp_path) == []


def test_overwrite_writes_beside_other_files_and_keeps_them(tmp_path, replay, no_figures):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("my notes")
    run(out, progress=False, overwrite=True)
    assert (out / "notes.txt").read_text() == "my notes"
    assert {p.name for p in out.iterdir()} == DATA_FILES | {MANIFEST, "notes.txt"}
    manifest = json.loads((out / MANIFEST).read_text())
    assert "notes.txt" not in manifest["files"]
    with pytest.raises(OutputDirectoryError, match="notes.txt"):  # still not ours
        run(out, progress=False)


@pytest.mark.parametrize("out", ["", "   "])
def test_the_empty_string_is_not_the_current_directory(tmp_path, monkeypatch, replay, out):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match=r"out must name a directory \(for the current one: "
                                         r"'\.'\)"):
        run(out, progress=False)
    assert list(tmp_path.iterdir()) == []


def test_a_file_is_not_a_directory(tmp_path, replay):
    (tmp_path / "f").write_text("x")
    with pytest.raises(ValueError, match=r"out '.*f' is a file, not a directory"):
        run(tmp_path / "f", progress=False)


def test_a_new_directory_and_its_parents_are_made(tmp_path, replay, no_figures):
    out = tmp_path / "a" / "b"
    run(out, progress=False)
    assert {p.name for p in out.iterdir()} == DATA_FILES | {MANIFEST}
    umask = os.umask(0)
    os.umask(umask)
    assert out.stat().st_mode & 0o777 == 0o777 & ~umask  # not the private temporary mode
    assert leftovers(out.parent) == []


def test_a_symbolic_link_writes_into_its_directory(tmp_path, replay, no_figures):
    real = tmp_path / "real"
    real.mkdir()
    (tmp_path / "link").symlink_to(real)
    run(tmp_path / "link", progress=False)
    assert (tmp_path / "link").is_symlink()
    assert {p.name for p in real.iterdir()} == DATA_FILES | {MANIFEST}


def test_beside_not_writable_the_temporary_directory_is_inside(reproduction, tmp_path,
                                                                replay, no_figures,
                                                                monkeypatch):
    """An output directory whose parent cannot be written (or is another filesystem, as a
    mount point): the temporary directory goes inside it, and is removed."""
    out = previous_run(reproduction, tmp_path)
    real_mkdtemp, made = tempfile.mkdtemp, []

    def mkdtemp(prefix, dir):
        if os.path.samefile(dir, tmp_path):
            raise PermissionError(13, "Permission denied", str(dir))
        made.append(real_mkdtemp(prefix=prefix, dir=dir))
        return made[-1]

    monkeypatch.setattr(tempfile, "mkdtemp", mkdtemp)
    run(out, progress=False)
    assert [os.path.dirname(m) for m in made] == [str(out)]
    assert {p.name for p in out.iterdir()} == DATA_FILES | {MANIFEST}


def test_a_previous_reproduction_is_replaced_as_a_whole(reproduction, tmp_path, replay,
                                                        no_figures):
    """The previous run wrote 9 figures; this one none (no matplotlib): they go too."""
    out = previous_run(reproduction, tmp_path)
    old = json.loads((out / "results.json").read_text())
    replay(lambda r: r["table1"][0].update(f_phase_hz=1.25))
    run(out, progress=False)
    assert {p.name for p in out.iterdir()} == DATA_FILES | {MANIFEST}
    new = json.loads((out / "results.json").read_text())
    assert new["table1"][0]["f_phase_hz"] == 1.25 != old["table1"][0]["f_phase_hz"]
    assert new["meta"]["figures"] == []
    assert "| 50 | 7.574 | 1.25 |" in (out / "report.md").read_text()
    assert leftovers(tmp_path) == []


def test_a_directory_without_manifest_is_not_overwritten(reproduction, tmp_path, replay,
                                                          no_figures):
    """Files of a reproduction without its manifest are not known to be ours: refused; with
    ``overwrite=True`` the new outputs are written beside them (and none of them deleted)."""
    out = previous_run(reproduction, tmp_path)
    (out / MANIFEST).unlink()
    before = {p.name for p in out.iterdir()}
    with pytest.raises(OutputDirectoryError):
        run(out, progress=False)
    assert {p.name for p in out.iterdir()} == before
    run(out, progress=False, overwrite=True)
    assert {p.name for p in out.iterdir()} == before | {MANIFEST}


def nan_in_results(r):
    r["flexible_panel"][3]["xi_pct"] = float("nan")


FAILURES = {
    # a NaN reaching json.dump(..., allow_nan=False), after the CSV files are written
    "nan": ("results", nan_in_results, ValueError, "Out of range float values"),
    # a full disk at the third CSV file
    "disk-full": ("_write_csv", 3, OSError, "No space left on device"),
    # Ctrl-C while the report is written
    "ctrl-c": ("report_markdown", 1, KeyboardInterrupt, None),
}


@pytest.mark.parametrize("failure", list(FAILURES))
def test_a_failure_leaves_the_previous_outputs_untouched(reproduction, tmp_path, replay,
                                                         no_figures, monkeypatch, failure):
    out = previous_run(reproduction, tmp_path)
    before = snapshot(out)
    target, arg, error, match = FAILURES[failure]
    if target == "results":
        replay(arg)
    else:
        real, calls = getattr(reproduce, target), []

        def failing(*args, **kwargs):
            calls.append(1)
            if len(calls) == arg:
                raise (error() if error is KeyboardInterrupt
                       else error(28, "No space left on device"))
            return real(*args, **kwargs)

        monkeypatch.setattr(reproduce, target, failing)
    with pytest.raises(error, match=match):
        run(out, progress=False, n_sweep=4)
    assert snapshot(out) == before  # byte for byte, no file added or removed
    assert leftovers(tmp_path) == []


def test_ctrl_c_ends_the_command_with_one_line_and_130(reproduction, tmp_path, replay,
                                                       no_figures, monkeypatch, capsys):
    out = previous_run(reproduction, tmp_path)
    before = snapshot(out)

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(reproduce, "_write_json", interrupted)
    try:
        code = main(["reproduce", "--out", str(out), "--quiet"])
    except KeyboardInterrupt:
        pytest.fail("KeyboardInterrupt escaped main(): a traceback, not one line")
    assert code == 130
    err = capsys.readouterr().err
    assert err == (f"narrowgap reproduce: interrupted; nothing written to {out} (what it held "
                   "before is unchanged)\n")
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


def test_the_command_refuses_other_files_naming_its_options(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "data.csv").write_text("1,2\n")
    assert main(["reproduce", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith(f"narrowgap reproduce: error: --out '{out}' holds files that no "
                          "reproduction wrote (data.csv)")
    assert "pass --overwrite" in err and "overwrite=True" not in err
    assert (out / "data.csv").read_text() == "1,2\n"
