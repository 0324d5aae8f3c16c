"""The README's scripts run as written, and what they print is the paper's physics.

Each test reads one number from a script's printed output and checks it against a reference
independent of the code: the paper's Table I and its quoted added masses, with the documented
model-vs-experiment difference as the tolerance, and exact limits (the inviscid incompressible
added mass, the Levy solution of the vacuum mode). A printed number carries half a unit of its
last digit of rounding, allowed for in the bounds.
"""

import contextlib
import io
import math
import re
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from skfem_narrowgap.paper.data import FLEXIBLE_PANEL, QUOTED, TABLE_I, TRANSLATING_PANEL
from skfem_narrowgap.reference.levy import levy_ss_free_frequencies

README = Path(__file__).resolve().parents[1] / "README.md"

H0_MM, F_MEASURED, XI_MEASURED = TABLE_I[-1]  # Table I, 3 mm: 3.223 Hz, 44.1 %
# The model's phase resonance lies 8-13 % above the measured one of Table I at every gap
# (tests/paper/test_experiments.py, the documented model-vs-experiment difference).
F_OFFSET = (0.08, 0.13)


def _blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


@cache
def run_script(i: int) -> tuple[dict, str]:
    """Run the README's i-th Python script once: its namespace and what it printed."""
    ns: dict = {"__name__": "__readme__"}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(_blocks()[i], str(README), "exec"), ns)  # noqa: S102 - the README's code
    return ns, out.getvalue()


def printed(i: int, pattern: str) -> tuple[float, ...]:
    """The numbers a script printed, by a regular expression with one group per number."""
    m = re.search(pattern, run_script(i)[1])
    assert m, f"script {i + 1} printed no match for {pattern!r}:\n{run_script(i)[1]}"
    return tuple(float(g) for g in m.groups())


def printed_arrays(i: int) -> list[np.ndarray]:
    """The numpy arrays a script printed, in order."""
    return [np.array(a.split(), dtype=float)
            for a in re.findall(r"\[([^\]]*)\]", run_script(i)[1])]


def rigid_line1():
    return printed(0, r"phase resonance (\d+\.\d+) Hz \(measured (\d+\.\d+) Hz\)")


def rigid_line2():
    return printed(0, r"damping ratio (\d+\.\d+) % \(measured (\d+\.\d+) %\), "
                      r"added mass (\d+\.\d+) kg")


def test_every_readme_script_has_its_checks():
    """The tests below check the README's two scripts; a new script needs tests of its own."""
    assert len(_blocks()) == 2


def test_rigid_panel_script_is_the_3mm_experiment():
    """The first script is Table I's 3 mm gap and quotes its measured values."""
    assert run_script(0)[0]["h0"] == pytest.approx(H0_MM * 1e-3, rel=1e-15)
    assert rigid_line1()[1] == F_MEASURED
    assert rigid_line2()[1] == XI_MEASURED


def test_rigid_panel_script_phase_resonance():
    """Printed phase resonance: 8-13 % above the measured 3.223 Hz (Table I, 3 mm), and below
    the vacuum frequency, 9.74 Hz (section 3.1)."""
    f = rigid_line1()[0]
    assert (1 + F_OFFSET[0]) * F_MEASURED - 5e-4 < f < (1 + F_OFFSET[1]) * F_MEASURED + 5e-4
    assert f < TRANSLATING_PANEL.f_vacuum_stated_hz


def test_rigid_panel_script_damping_ratio():
    """Printed damping ratio: within a factor two of the measured 44.1 % (Table I, 3 mm; the
    bound of the model against every measured gap up to 35 mm, tests/paper/test_experiments.py) and
    below critical ("For a gap of 3 mm the damping is almost critical", section 3.1)."""
    xi = rigid_line2()[0]
    assert XI_MEASURED / 2 < xi + 0.05 and xi - 0.05 < 2 * XI_MEASURED
    assert xi < 100.0


def test_rigid_panel_script_added_mass():
    """Printed added mass against the paper's "added mass for a gap of 3 mm is 20 kg"
    (section 3.1), which is K / w^2 - m at the measured 3.223 Hz: the model's phase resonance
    lies 8-13 % higher, so its added mass lies in [K / (1.13 w)^2 - m, K / (1.08 w)^2 - m] =
    [15.5, 17.2] kg. And above the exact inviscid incompressible limit rho0 J / (4 h0) =
    12.97 kg (J = 0.1405770 (2 l)^4, the torsion constant of the square): viscosity adds mass."""
    m_a = rigid_line2()[2]
    e = TRANSLATING_PANEL
    w = 2 * math.pi * F_MEASURED
    lo, hi = (e.stiffness / ((1 + d) * w) ** 2 - e.mass for d in F_OFFSET[::-1])
    assert lo - 0.05 < m_a < hi + 0.05
    assert m_a < QUOTED["translating_added_mass_3mm_kg"]
    assert 1.2 * 0.1405770 * (2 * e.lx) ** 4 / (4 * H0_MM * 1e-3) < m_a - 0.05


def test_coupled_panel_script_added_mass():
    """Printed generalized added mass of the first mode: the paper's 22 kg at 10 mm
    (section 4.4, after the captions of figures 11-13); 3 % for its two figures."""
    assert run_script(1)[0]["gap"].h0 == pytest.approx(10e-3, rel=1e-15)
    m_a = printed_arrays(1)[2]
    assert m_a[0] == pytest.approx(QUOTED["flexible_added_mass_10mm_kg"], rel=0.03)


def test_coupled_panel_script_frequency():
    """Printed first frequency: the exact (Levy) vacuum frequency lowered by the paper's
    22 kg of added mass on the 2.35 kg panel, f_vac / sqrt(1 + m_a / m); the 3 % of the 22 kg
    are 3 % x 22 / (2 (2.35 + 22)) = 1.4 % on the frequency."""
    p = FLEXIBLE_PANEL
    f_vac = levy_ss_free_frequencies(2 * p["lx"], 2 * p["ly"], p["youngs_modulus"],
                                     p["poisson_ratio"], p["thickness"], p["density"], 1)[0][0]
    m = p["density"] * p["thickness"] * 4 * p["lx"] * p["ly"]
    m_a = QUOTED["flexible_added_mass_10mm_kg"]
    f1 = printed_arrays(1)[0][0]
    assert f1 == pytest.approx(f_vac / math.sqrt(1 + m_a / m), rel=0.03 * m_a / (2 * (m + m_a)))


def test_coupled_panel_script_receptance_peaks_at_the_first_mode():
    """Of the three frequencies swept (5, 10, 15 Hz), the receptance is largest at 10 Hz,
    the one nearest the first coupled mode (the 10.3 Hz the previous test checks)."""
    h = printed_arrays(1)[3]
    assert h[1] > h[0] and h[1] > h[2]


# ------------------------------------------------------------------ set-up and tests
def _bash_blocks() -> list[str]:
    return [b.strip() for b in re.findall(r"```bash\n(.*?)```", README.read_text(), flags=re.S)]


def test_the_two_setup_commands_make_two_fresh_environments():
    reproduce, tests = _bash_blocks()[:2]
    folders = [re.match(r"python3 -m venv (\S+) && \. \1/bin/activate && pip install ", b)
               for b in (reproduce, tests)]
    assert all(folders), (reproduce, tests)
    assert folders[0].group(1) != folders[1].group(1)
    assert tests.endswith('pip install ".[test]" && pytest')


def test_ci_runs_the_readmes_test_command_word_for_word_from_nothing():
    tests = _bash_blocks()[1]
    ci = (README.parent / ".ci" / "run").read_text()
    line = next(ln for ln in ci.splitlines() if tests in ln)
    assert not line.lstrip().startswith("#")
    folder = tests.split()[3]
    assert f"rm -rf {folder}\n" in ci.split(line)[0]  # a fresh environment, also locally


def test_the_readme_says_what_the_tests_cost_and_offers_a_quick_subset():
    text = " ".join(README.read_text().split())
    assert "[test]` brings Intel MKL" in text and "and Dask" in text and "1.4 GB" in text
    assert re.search(r"The whole suite takes about \d+ minutes", text)
    assert '`pytest -m "not slow"`' in text
    pyproject = (README.parent / "pyproject.toml").read_text()
    assert re.search(r'^markers = \["slow: ', pyproject, flags=re.M)
    assert '--strict-markers' in pyproject
    marked = [p for p in (README.parent / "tests").rglob("test_*.py")
              if "pytest.mark.slow" in p.read_text()]
    assert len(marked) >= 5


def test_the_first_script_says_why_model_and_measurement_differ():
    """The README explains the printed 32.4 % beside the measured 44.1 %: model against
    experiment (Table I), in the paragraph after the first script."""
    text = README.read_text()
    after = text[text.index(_blocks()[0]) + len(_blocks()[0]):].split("```python")[0]
    assert f"{rigid_line2()[0]:.1f} %" in after and f"{XI_MEASURED} %" in after
    assert f"{rigid_line1()[0]:.3f} Hz" in after and f"{F_MEASURED} Hz" in after
    assert "between the model and the experiment" in after and "Table I" in after
