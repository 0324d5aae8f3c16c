"""`narrowgap reproduce` end to end (small sweeps), and the command line."""

import json

import pytest

from skfem_narrowgap.cli import main
from skfem_narrowgap.paper.reproduce import run


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    run(out, progress=False, n_sweep=4)
    return out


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


def test_cli_help_and_errors(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--help"])
    assert e.value.code == 0
    assert "reproduce" in capsys.readouterr().out
    assert main(["parameters", "--frequency", "5", "--gap-mm", "-3"]) == 2
    assert "h0" in capsys.readouterr().err
    assert main(["parameters", "--frequency", "5", "--gap-mm", "3"]) == 0
    assert "shear wave number" in capsys.readouterr().out
    assert main(["reproduce", "--out", "/proc/no-such-dir", "--quiet"]) == 1
    assert "--out" in capsys.readouterr().err
    assert main(["reproduce", "--n-sweep", "1", "--quiet"]) == 2
    assert "--n-sweep" in capsys.readouterr().err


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
