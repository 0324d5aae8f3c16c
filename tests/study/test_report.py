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


def _drawn(monkeypatch):
    """Spy on Axes.plot and pyplot.close: the lines drawn (x, y) and the figures written."""
    import matplotlib.axes
    import matplotlib.pyplot

    lines, figures = [], []
    plot = matplotlib.axes.Axes.plot

    def spy(self, *args, **kwargs):
        lines.append((list(args[0]), list(args[1])))
        return plot(self, *args, **kwargs)

    monkeypatch.setattr(matplotlib.axes.Axes, "plot", spy)
    monkeypatch.setattr(matplotlib.pyplot, "close", figures.append)
    return lines, figures


def test_a_zipped_study_joins_its_points_in_order(tmp_path, monkeypatch):
    """grid = "zip": one line through the points in their order, no zigzag joining points
    that are neighbours only once sorted by another parameter; against the first swept key
    when it is monotonic, else against the point index, and the axis says so."""
    from skfem_narrowgap.study import zipped

    lines, figures = _drawn(monkeypatch)
    h0 = [3e-3, 5e-3, 4e-3, 6e-3]  # not monotonic: against the point index
    result = run_study(Study(build_rigid, zipped(h0_m=h0, model=["viscothermal", "inviscid",
                                                                 "viscothermal", "inviscid"]),
                             RigidResponse()))
    files = write_outputs(result, tmp_path / "index")
    f = [row["f_eig_hz"] for row in result.table.rows()]
    assert [p.name for p in files["plots"]] == ["first_mode_vs_point.png"]
    assert lines[0] == ([0, 1, 2, 3], f)
    label = figures[0].axes[0].get_xlabel()
    assert "point" in label and "h0_m, model vary together" in label

    lines.clear()
    figures.clear()
    result = run_study(Study(build_rigid, zipped(h0_m=[3e-3, 4e-3, 5e-3],
                                                 model=["inviscid", "viscothermal",
                                                        "inviscid"]), RigidResponse()))
    files = write_outputs(result, tmp_path / "along")
    assert [p.name for p in files["plots"]] == ["first_mode_vs_h0_m.png"]
    assert lines[0] == ([3e-3, 4e-3, 5e-3], [row["f_eig_hz"] for row in result.table.rows()])
    assert figures[0].axes[0].get_xlabel() == "h0 (mm); model varies with it, point by point"


def test_tick_labels_of_metres_do_not_overlap(tmp_path, monkeypatch):
    """h0 in metres over 2-4 mm: short tick labels in mm that do not run into each other."""
    import numpy as np

    _, figures = _drawn(monkeypatch)
    result = run_study(Study(build_rigid, grid(h0_m=list(np.linspace(2e-3, 4e-3, 9))),
                             RigidResponse()))
    write_outputs(result, tmp_path)
    fig = figures[0]
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        ticks = [t for t in ax.get_xticklabels() if t.get_text()]
        boxes = sorted((t.get_window_extent(renderer) for t in ticks), key=lambda b: b.x0)
        assert len(ticks) >= 3
        assert all(a.x1 < b.x0 for a, b in zip(boxes[:-1], boxes[1:], strict=False))
        assert ax.get_xlabel() == "h0 (mm)" and all(len(t.get_text()) <= 4 for t in ticks)


def test_axis_labels_with_si_prefixes():
    from skfem_narrowgap.study.report import axis_label

    assert axis_label("h0_m", [2e-3, 4e-3]) == ("h0 (mm)", 1e-3)
    assert axis_label("pressure_pa", [100.0, 101325.0]) == ("pressure (kPa)", 1e3)
    assert axis_label("temperature_k", [216.65, 288.15]) == ("temperature (K)", 1.0)
    assert axis_label("model", ["inviscid"]) == ("model", 1.0)
