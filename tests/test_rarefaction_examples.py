"""The MEMS example's rarefaction sweep (docs/examples/mems_squeeze_film.py)."""

from __future__ import annotations

import runpy
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "docs" / "examples"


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
