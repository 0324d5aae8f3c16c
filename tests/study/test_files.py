"""Study files and ``narrowgap study``: both example files run through the command
line, their points equal direct computations, re-runs compute nothing, and bad files are
refused with one line naming the key, its value and what is valid.

References: ``coupled_modes`` on panels built directly (the paper's
flexible panel, the ``paper_panel`` fixture; a Morley plate on the Gmsh file
built by hand). SI units, time dependence exp(i omega t).
"""

from __future__ import annotations

import csv
import json
import warnings
from pathlib import Path

import pytest

from skfem_narrowgap import (
    CoupledPanel,
    GapFE,
    ModelValidityWarning,
    Plate,
    PlateMaterial,
    RigidGapFE,
    RigidPanel,
    air,
    coupled_modes,
    rectangle_mesh,
)
from skfem_narrowgap.cli import EXIT_POINTS_FAILED, main
from skfem_narrowgap.fe.meshes.read import load_mesh
from skfem_narrowgap.study.files.keys import StudyFileError
from skfem_narrowgap.study.files.read import read_study

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "docs" / "examples"


def read_table(path: Path) -> list[dict]:
    with path.open(encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.slow
def test_flexible_panel_example(tmp_path, capsys, paper_panel):
    out = tmp_path / "flex"
    assert main(["study", str(EXAMPLES / "flexible_panel_study.toml"), "--out", str(out),
                 "--quiet"]) == 0
    rows = read_table(out / "table.csv")
    assert len(rows) == 6 and {r["status"] for r in rows} == {"done"}
    for r in rows:
        h0, model = float(r["h0_m"]), r["model"]
        m = coupled_modes(paper_panel(h0, 8, model=model), 1)
        assert float(r["frequency_hz"]) == pytest.approx(m.frequency_hz[0], rel=1e-12)
        assert float(r["damping_ratio"]) == pytest.approx(m.damping_ratio[0], abs=1e-12)
        assert float(r["added_mass_kg"]) == pytest.approx(m.added_mass[0], rel=1e-12)
    by = {(float(r["h0_m"]), r["model"]): r for r in rows}
    # the guide's table (8 x 8): 10 mm viscothermal 10.32 Hz, 3.4 %, 22 kg
    ten = by[(10e-3, "viscothermal")]
    assert float(ten["frequency_hz"]) == pytest.approx(10.32, abs=0.01)
    assert float(ten["damping_ratio"]) == pytest.approx(0.034, abs=1e-3)
    table = json.loads((out / "table.json").read_text())
    assert table["n_rows"] == 6 and "frequency_hz" in table["columns"]
    report = (out / "report.md").read_text()
    assert "6 points: 6 done, 0 failed" in report
    assert "| 2 | 0.01 | viscothermal | 0 | 10.3227 | 3.367 | 21.7909 |" in report
    for png in ("first_mode_vs_h0_m.png", "first_mode_vs_model.png"):
        assert (out / png).stat().st_size > 10_000
    text = capsys.readouterr().out
    assert "6 computed, 0 from an earlier run, 0 failed" in text
    # the same command again: nothing computed, the same table
    before = (out / "table.csv").read_text()
    assert main(["study", str(EXAMPLES / "flexible_panel_study.toml"), "--out", str(out),
                 "--quiet", "--no-plots"]) == 0
    assert "0 computed, 6 from an earlier run" in capsys.readouterr().out
    assert (out / "table.csv").read_text() == before


def test_launch_ascent_example(tmp_path, capsys):
    out = tmp_path / "ascent"
    assert main(["study", str(EXAMPLES / "launch_ascent_study.toml"), "--out", str(out),
                 "--quiet", "--no-plots"]) == 0
    rows = read_table(out / "table.csv")
    spec = read_study(EXAMPLES / "launch_ascent_study.toml")
    assert [float(r["pressure_pa"]) for r in rows] == \
        [p["pressure_pa"] for p in spec.study.points]
    assert float(rows[0]["pressure_pa"]) == 101325.0 and float(rows[-1]["pressure_pa"]) == 100
    mesh = load_mesh(ROOT / "meshes" / "holed_panel_tri.msh")
    plate = Plate(mesh, PlateMaterial.isotropic(70e9, 0.33, 3e-3, 2700.0,
                                                nonstructural_mass=1.0))
    for r in (rows[0], rows[-1]):
        gas = air(float(r["pressure_pa"]), float(r["temperature_k"]))
        with warnings.catch_warnings():  # Kn > 0.01 at 100 Pa: expected (and reported)
            warnings.simplefilter("ignore", ModelValidityWarning)
            gap = GapFE(mesh, h0=5e-3, gas=gas, open=("left", "right", "bottom", "top",
                                                      "hole"))
        panel = CoupledPanel(plate, {"left": "simply_supported", "right": "simply_supported"},
                             gap)
        m = coupled_modes(panel, 1)
        assert float(r["frequency_hz"]) == pytest.approx(m.frequency_hz[0], rel=1e-12)
        assert float(r["damping_ratio"]) == pytest.approx(m.damping_ratio[0], abs=1e-12)
    # the air's added mass goes as the pressure falls: the frequency rises
    f = [float(r["frequency_hz"]) for r in rows]
    assert f == sorted(f)
    report = (out / "report.md").read_text()
    # 100 Pa: outside the no-slip range, reported with the point that gave it
    assert "* point 4: ModelValidityWarning: Knudsen number" in report
    assert "| point | pressure_pa | temperature_k | mode | f = \\|omega\\|/2 pi (Hz) |" \
        in report  # the pipes of |omega| escaped in the markdown table
    text = capsys.readouterr()
    assert "1 point gave warnings" in text.out and "no plots" not in text.err


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "s.toml"
    path.write_text(text, encoding="utf-8")
    return path


BASE = """
[mesh]
rectangle_m = [0.5, 0.4]
elements = 4
[plate]
youngs_modulus_pa = 70e9
poisson_ratio = 0.3
thickness_m = 2e-3
density_kg_m3 = 2700.0
supports = { left = "clamped" }
[gap]
h0_m = [3e-3, 5e-3]
[compute]
what = "modes"
"""


@pytest.mark.parametrize("change, message", [
    (("h0_m = [3e-3, 5e-3]", "h0_m = [3e-3, -5e-3]"),
     "gap.h0_m[1] = -0.005 is not valid: must be a finite number > 0 m; valid range (0, inf) m"),
    (("h0_m = [3e-3, 5e-3]", 'h0_m = 3e-3\nmodel = "viscous"'),
     "gap.model = 'viscous' is not valid: must be one of 'viscothermal', 'isothermal', "
     "'adiabatic', 'inviscid', 'reynolds'"),
    (('left = "clamped"', 'left = "pinned"'),
     "plate.supports.left = 'pinned' is not valid: must be one of 'clamped', "
     "'simply_supported', 'free'"),
    (('left = "clamped"', 'hinge = "clamped"'),
     "plate.supports.hinge = 'clamped' is not valid: the mesh rectangle has no edge "
     "'hinge'; its edges: bottom, left, perimeter, right, top"),
    (("elements = 4", "elements = 4.5"),
     "mesh.elements = 4.5 is not valid: must be an integer >= 1"),
    (("thickness_m = 2e-3", "thickness = 2e-3"),
     "unknown key plate.thickness; valid keys of [plate]: youngs_modulus_pa, poisson_ratio, "
     "thickness_m"),
    (('what = "modes"', 'what = "eigen"'),
     "compute.what = 'eigen' is not valid: must be one of 'modes', 'harmonic', 'rigid'"),
    (('what = "modes"', 'what = "modes"\nfrequency_hz = [1.0]'),
     "compute.frequency_hz does not apply to what = 'modes'; its keys: what, n_modes"),
    (("[gap]", "[gas]\nair = \"paper\"\npressure_pa = 100.0\n[gap]"),
     "gas.pressure_pa = 100.0 is not valid: does not apply to air = 'paper'"),
    (("[gap]", "[gas]\npressure_pa = [1e5, 0.0]\n[gap]"),
     "gas.pressure_pa[1] = 0.0 is not valid: must be a finite number > 0 Pa"),
    (("rectangle_m = [0.5, 0.4]\nelements = 4", 'file = "missing.msh"'),
     "mesh.file = 'missing.msh' is not valid: no such file"),
    (("[mesh]", "[meshes]"), "unknown section [meshes]; valid sections: [study], [mesh]"),
    (('what = "modes"', 'what = "harmonic"\nfrequency_hz = [5.0]'),
     "what = 'harmonic' needs exactly one load"),
    (("h0_m = [3e-3, 5e-3]", "h0_m = [3e-3, 3e-3]"),
     "gap.h0_m = [0.003, 0.003] is not valid: the values of a swept key must differ"),
    (("poisson_ratio = 0.3", "poisson_ratio = [0.3, 0.5]"),
     "plate.poisson_ratio[1] = 0.5 is not valid: must be a finite number in (-1, 0.5); "
     "valid range (-1, 0.5)"),
    (("thickness_m = 2e-3\n", ""),
     "missing key plate.thickness_m (the plate thickness t: a number > 0 m, or a list of "
     "them to sweep)"),
    (('what = "modes"', 'n_modes = 2'),
     "missing key compute.what (one of 'modes', 'harmonic', 'rigid')"),
    (('what = "modes"', 'what = "harmonic"\nfrequency_hz = [5.0, 5.0]\nforce_at_m = [0, 0]'),
     "compute.frequency_hz = [5.0, 5.0] is not valid: the frequencies must differ"),
    (('what = "modes"', 'what = "harmonic"\nfrequency_hz = [5.0]\nbase_motion_m = 0.0'),
     "compute.base_motion_m = 0.0 is not valid: must be a nonzero number m (an amplitude)"),
    (('what = "modes"', 'what = "modes"\ntol = 0.1'),
     "compute.tol = 0.1 is not valid: must be a number in (0, 0.001] (relative)"),
    (("[gap]", "[gap]\nopen = [\"left\", \"hinge\"]"),
     "gap.open[1] = 'hinge' is not valid: the mesh rectangle has no edge 'hinge'"),
])
def test_bad_study_files(tmp_path, capsys, change, message):
    path = write(tmp_path, BASE.replace(*change))
    with pytest.raises(StudyFileError) as info:
        read_study(path)
    assert f"s.toml: {message}" in str(info.value)
    assert main(["study", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and message in err


def test_missing_file_and_options(tmp_path, capsys):
    assert main(["study", str(tmp_path / "none.toml")]) == 2
    assert "study file not found" in capsys.readouterr().err
    path = write(tmp_path, BASE)
    assert main(["study", str(path), "--workers", "0"]) == 2
    assert "--workers must be an integer >= 1" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["study", str(path), "--workers", "2", "--scheduler", "tcp://x:1"])
    path.write_text("[mesh\n")
    assert main(["study", str(path)]) == 2
    assert "not a valid TOML file" in capsys.readouterr().err
    # a scheduler that does not answer: one line naming it, exit code 2
    import dask

    path = write(tmp_path, BASE)
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        assert main(["study", str(path), "--scheduler", "tcp://127.0.0.1:1", "--out",
                     str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(
        "narrowgap study: error: cannot reach the Dask scheduler at 'tcp://127.0.0.1:1'")


def test_harmonic_rigid_and_failed_points_from_files(tmp_path, capsys):
    """A harmonic sweep and a rigid panel from files; points that fail give exit code 3, are
    named on stderr, and appear in the table as failed rows."""
    harmonic = BASE.replace('what = "modes"', """what = "harmonic"
frequency_hz = { start = 5.0, stop = 20.0, count = 4 }
force_at_m = [0.2, 0.1]
plate_points_m = [[0.2, 0.1]]
method = "direct"
""")
    path = write(tmp_path, harmonic)
    assert main(["study", str(path), "--out", str(tmp_path / "h"), "--quiet"]) == 0
    rows = read_table(tmp_path / "h" / "table.csv")
    assert [float(r["frequency_hz"]) for r in rows] == [5.0, 10.0, 15.0, 20.0] * 2
    assert (tmp_path / "h" / "response.png").exists()
    capsys.readouterr()
    # more modes than the clamped 4 x 4 plate has (79; its 100 DOFs pass the file check):
    # every point fails, none is dropped, and the report lists the failures (it used to die
    # on the table without a "mode" column)
    path = write(tmp_path, BASE.replace('what = "modes"', 'what = "modes"\nn_modes = 90'))
    assert main(["study", str(path), "--out", str(tmp_path / "bad"), "--quiet"]) == \
        EXIT_POINTS_FAILED
    err = capsys.readouterr().err
    assert "point 0 {'h0_m': 0.003} failed: ValueError: n_modes = 90 exceeds" in err
    assert "2 of 2 points failed" in err and "StudyWarning" not in err
    rows = read_table(tmp_path / "bad" / "table.csv")
    assert [r["status"] for r in rows] == ["failed", "failed"]
    assert len(list((tmp_path / "bad" / "failed").glob("*.json"))) == 2
    report = (tmp_path / "bad" / "report.md").read_text()
    assert "2 points: 0 done, 2 failed" in report
    assert "| 0 | 0.003 | failed |" in report and "| 1 | 0.005 | failed |" in report
    assert "* point 1 `{'h0_m': 0.005}`" in report and "n_modes = 90 exceeds" in report
    assert "no plots: no point is done" in report
    rigid = """
[mesh]
rectangle_m = [0.49, 0.49]
elements = 8
[gap]
h0_m = [3e-3, 10e-3]
[rigid]
mass_kg = 2.516
stiffness_n_m = 9424.0
[compute]
what = "rigid"
"""
    path = write(tmp_path, rigid)
    assert main(["study", str(path), "--out", str(tmp_path / "r"), "--quiet"]) == 0
    rows = read_table(tmp_path / "r" / "table.csv")
    for r in rows:
        gap = GapFE(rectangle_mesh(0.49, 0.49, 8, 8), h0=float(r["h0_m"]))
        direct = RigidPanel(2.516, 9424.0, RigidGapFE(gap).heave_load).response()
        assert float(r["f_phase_hz"]) == pytest.approx(direct.f_phase_hz, rel=1e-12)
        assert float(r["xi_eig"]) == pytest.approx(direct.xi_eig, rel=1e-12)
    # the translating panel of section 3.1 at 3 mm (the series: 3.638 Hz)
    assert float(rows[0]["f_phase_hz"]) == pytest.approx(3.638, rel=0.01)


def test_the_study_guide_examples_run():
    """The ``>>>`` examples of docs/study.rst (also run by the Sphinx doctest build), with
    its testsetup and the doctest_global_setup of docs/conf.py."""
    import doctest
    import tempfile

    import numpy as np

    before = np.get_printoptions()
    np.set_printoptions(precision=6, suppress=True)
    try:
        result = doctest.testfile(str(ROOT / "docs" / "study.rst"), module_relative=False,
                                  globs={"np": np, "tempfile": tempfile}, report=True,
                                  optionflags=doctest.ELLIPSIS)
    finally:
        np.set_printoptions(**before)
    assert result.attempted >= 10 and result.failed == 0


@pytest.mark.filterwarnings("ignore::skfem_narrowgap.ModelValidityWarning")  # Kn 0.07, meant
def test_rarefaction_is_a_sweepable_gap_key(tmp_path):
    """``gap.rarefaction = ["none", "slip"]``: the points' modes are those of the panel built
    directly with and without slip (CoupledPanel.with_gap_parameters), to 1e-12."""
    text = BASE.replace("h0_m = [3e-3, 5e-3]",
                        'h0_m = 3e-4\nrarefaction = ["none", "slip"]') + \
        "[gas]\npressure_pa = 300.0\ntemperature_k = 288.15\n"
    spec = read_study(write(tmp_path, text))
    result = spec.study.run(tmp_path / "out", progress=False)
    result.check()
    mesh = rectangle_mesh(0.5, 0.4, 4, 4)
    material = PlateMaterial.isotropic(70e9, 0.3, 2e-3, 2700.0)
    panel = CoupledPanel(Plate(mesh, material), {"left": "clamped"},
                         GapFE(mesh, h0=3e-4, gas=air(300.0, 288.15), open=("perimeter",)))
    for rarefaction in ("none", "slip"):
        row = next(result.table.where(rarefaction=rarefaction).rows())
        direct = coupled_modes(panel.with_gap_parameters(
            rarefaction=None if rarefaction == "none" else "slip"), 1)
        assert row["frequency_hz"] == pytest.approx(direct.frequency_hz[0], rel=1e-12)
