"""Progress as a person sees it (solvers/progress.py): lines, not carriage returns, in a log.

pytest's capture makes stderr a file, not a terminal: what a log file would receive.
"""

from __future__ import annotations

import pytest

from skfem_narrowgap import PointForce, coupled_modes
from skfem_narrowgap.solvers.progress import Progress


@pytest.fixture(scope="module")
def panel(paper_panel):
    return paper_panel(10e-3, 4)


def test_lines_in_a_log(capsys):
    p = Progress(True, "work", total=3, unit="Hz")
    p.note("stage one")
    for i in (1, 2, 3):
        p(i, 3, 10.0 * i)
    err = capsys.readouterr().err
    assert "\r" not in err
    lines = err.splitlines()
    assert lines[0].startswith("work: stage one (") and len(lines) == 4
    assert lines[-1].startswith("work: 3/3, 30 Hz, ")


def test_a_mode_search_reports_from_its_first_stage(panel, capsys):
    coupled_modes(panel, 2, progress=True)
    lines = capsys.readouterr().err.splitlines()
    assert lines[0].startswith("coupled modes: vacuum-mode reduction")
    assert any(line.startswith("coupled modes: 2/2, ") for line in lines)
    assert all("\r" not in line for line in lines)


def test_a_direct_sweep_reports_every_frequency(panel, capsys):
    panel.harmonic_response([5.0, 6.0, 7.0], PointForce((0.1, 0.1)), method="direct",
                            progress=True)
    lines = capsys.readouterr().err.splitlines()
    assert [line.split(",")[0] for line in lines] == [
        "harmonic response: 1/3", "harmonic response: 2/3", "harmonic response: 3/3"]


@pytest.mark.parametrize("bad", ["50", True, -5.0, float("nan")],
                         ids=["string", "bool", "negative", "nan"])
def test_target_hz_must_be_a_positive_number(panel, bad):
    with pytest.raises(ValueError, match=r"target_hz must be > 0 Hz"):
        coupled_modes(panel, 1, target_hz=bad)
