"""The user guide (docs/guide.rst) says which gas a GapFE uses by default, with the numbers of
the code, and shows how to export one mode; the doctest build (``cd docs && sphinx-build -b
doctest . /tmp/guide_dt``) runs the examples, this test checks they are there and agree with
the defaults of the code (read here by ``inspect``, not from the guide)."""

import inspect
import re
from pathlib import Path

from skfem_narrowgap.coupled.modes_result import CoupledModes
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.io.export import write_modes
from skfem_narrowgap.physics.gas import PAPER_AIR, air

GUIDE = (Path(__file__).resolve().parents[1] / "docs" / "guide.rst").read_text()


def _section(start: str, end: str) -> str:
    return GUIDE[GUIDE.index(start):GUIDE.index(end, GUIDE.index(start))]


def _examples(text: str) -> list[str]:
    return [line.strip()[4:] for line in text.splitlines()
            if line.strip().startswith((">>> ", "... "))]


def _grouped(value: float) -> str:
    """98928 -> '98 928' (the guide's thousands separator)."""
    return f"{round(value):,}".replace(",", " ")


def test_the_guide_names_the_default_gas_with_the_codes_numbers():
    assert inspect.signature(GapFE).parameters["gas"].default is PAPER_AIR
    text = _section("Which gas?", "Is the model valid here?")
    prose = " ".join(text.split())
    assert f"{_grouped(PAPER_AIR.mean_pressure)} Pa" in prose  # 98 928 Pa
    assert f"{PAPER_AIR.temperature:g} K" in prose  # 290 K
    assert f"{_grouped(air().mean_pressure)} Pa" in prose and f"({air().temperature:g} K)" in prose
    code = _examples(text)
    assert any("GapFE(" in line and ".gas is PAPER_AIR" in line for line in code)
    # the printed numbers are the code's
    assert f"p0 = {PAPER_AIR.mean_pressure:.0f} Pa, T0 = {PAPER_AIR.temperature:.2f} K" in text


def test_the_guide_exports_one_mode_with_select():
    text = _section("Exporting to ParaView", "Units and sign conventions")
    calls = [line for line in _examples(text) if "write_modes(" in line]
    one = [line for line in calls if re.search(r"modes\.select\(\[\d+\]\)", line)]
    assert one, f"no write_modes(..., modes.select([k])) example in the guide: {calls}"
    assert list(inspect.signature(CoupledModes.select).parameters) == ["self", "indices"]
    assert list(inspect.signature(write_modes).parameters)[:3] == ["prefix", "system", "modes"]
