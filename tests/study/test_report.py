"""The study report (study/report.py): every mode of every point (frequency, damping ratio,
added mass), the task in words, the fixed values without the file's internals, legends with
units, and any table -- one whose every point failed included."""

from __future__ import annotations

import matplotlib
import pytest
from study_models import build_flexible, build_rigid

from skfem_narrowgap import coupled_modes
from skfem_narrowgap.study import Modes, RigidResponse, Study, StudyWarning, grid, run_study
from skfem_narrowgap.study.report import describe_task, parameter_label, write_outputs

matplotlib.use("Agg")


def test_every_mode_with_its_added_mass(tmp_path):
    result = run_study(Study(build_flexible, grid(h0_m=[10e-3]), Modes(n_modes=3)),
                       tmp_path / "out")
    files = write_outputs(result, fixed={"what": "coupled", "gas": "paper", "mesh": None})
    report = files["report"].read_text()
    modes = coupled_modes(build_flexible({"h0_m": 10e-3}), 3)
    assert "| point | h0_m | mode | f = \\|omega\\|/2 pi (Hz) | damping ratio " \
           "Im omega/\\|omega\\| (%) | added mass (kg) |" in report
    for j in range(3):
        assert (f"| 0 | 0.01 | {j} | {modes.frequency_hz[j]:.6g} | "
                f"{100 * modes.damping_ratio[j]:.4g} | {modes.added_mass[j]:.6g} |") in report
    assert "Task: modes: n_modes = 3, tol = 1e-10\n" in report  # not a raw dict
    assert "| gas | paper |" in report and "| what |" not in report and "| mesh |" not in report


def test_a_table_without_task_columns(tmp_path):
    """Every point failed: the report lists them (the writer used to stop at the missing
    ``mode`` column), and there are no plots, saying why."""
    with pytest.warns(StudyWarning):
        result = run_study(Study(build_flexible, grid(h0_m=[3e-3, 5e-3]), Modes(n_modes=500)),
                           tmp_path / "out")
    files = write_outputs(result)
    report = files["report"].read_text()
    assert "| point | h0_m | status |" in report and "| 1 | 0.005 | failed |" in report
    assert "## Failed points" in report and "n_modes = 500 exceeds" in report
    assert files["plots"] == [] and files["plot_note"] == "no plots: no point is done"
    rigid = run_study(Study(build_rigid, grid(h0_m=[3e-3, 5e-3]), RigidResponse()))
    files = write_outputs(rigid, tmp_path / "rigid")
    assert "| added mass (kg, or kg m^2) |" in files["report"].read_text()


def test_task_and_legend_text():
    assert describe_task({"kind": "harmonic", "frequency_hz": [1.0, 2.0, 3.0, 4.0, 5.0],
                          "load": {"type": "skfem_narrowgap.coupled.loads.PointForce",
                                   "xy": [0.1, 0.2], "amplitude": 1.0},
                          "plate_points": None, "method": "auto"}) == (
        "harmonic: frequency_hz = 5 values from 1 to 5, load = PointForce(xy = [0.1, 0.2], "
        "amplitude = 1), method = auto")
    assert parameter_label("pressure_pa", 101325.0) == "pressure = 101325 Pa"
    assert parameter_label("temperature_k", 288.15) == "temperature = 288.15 K"
    assert parameter_label("h0_m", 0.003) == "h0 = 0.003 m"
    assert parameter_label("model", "inviscid") == "model = inviscid"
    assert parameter_label("density_kg_m3", 2700.0) == "density = 2700 kg/m^3"


def test_plot_legends_carry_units(tmp_path, monkeypatch):
    import matplotlib.axes

    labels = []
    plot = matplotlib.axes.Axes.plot

    def spy(self, *args, label=None, **kwargs):
        labels.append(label)
        return plot(self, *args, label=label, **kwargs)

    monkeypatch.setattr(matplotlib.axes.Axes, "plot", spy)
    result = run_study(Study(build_rigid, grid(h0_m=[3e-3, 5e-3], model=["viscothermal",
                                                                          "inviscid"]),
                             RigidResponse()))
    write_outputs(result, tmp_path)
    assert "h0 = 0.003 m" in labels and "model = inviscid" in labels
