"""The ``narrowgap`` command line: options, messages and exit codes.

Reference values for air at other temperatures are not the package's: the density from the
ideal-gas law rho = p / (R T), R = 287.05 J/(kg K); the viscosity from tables (Incropera et
al., *Fundamentals of Heat and Mass Transfer*, Table A.4: 159.6e-7 Pa s at 250 K; the ISA sea
level value 1.789e-5 Pa s at 288.15 K).
"""

import math
import re

import pytest

from skfem_narrowgap import cli
from skfem_narrowgap.cli import main
from skfem_narrowgap.paper import reproduce

PARAMS = ["parameters", "--frequency", "5", "--gap-mm", "3"]


def shear_wave_number(out):
    return float(re.search(r"shear wave number s = (\S+)", out).group(1))


def one_line_error(capsys, *needles):
    """The stderr of a refused command: one line, no traceback, naming every needle."""
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in err, (needle, err)
    return err


def no_escape(argv):
    """main(argv), failing the test (not ending the session) if Ctrl-C escapes it."""
    try:
        return main(argv)
    except KeyboardInterrupt:
        pytest.fail("KeyboardInterrupt escaped main(): a traceback, not one line")


def test_help_and_version(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--help"])
    assert e.value.code == 0
    assert "reproduce" in capsys.readouterr().out
    with pytest.raises(SystemExit) as e:
        main(["reproduce", "--help"])
    assert e.value.code == 0
    assert "--overwrite" in capsys.readouterr().out
    assert main([]) == 2


def test_parameters_of_the_paper_air(capsys):
    assert main(PARAMS) == 0
    out = capsys.readouterr().out
    assert "gas: the paper's air (eq. 21), p0 = 98927.8 Pa, T0 = 290 K" in out
    # s = h0 sqrt(rho0 omega / mu) with eq. (21): rho0 = 1.2 kg/m^3, mu = 18.2e-6 Pa s
    assert shear_wave_number(out) == pytest.approx(
        3e-3 * math.sqrt(1.2 * 2 * math.pi * 5 / 18.2e-6), rel=1e-5)


def test_temperature_alone_applies(capsys):
    """--temperature without --pressure was silently ignored (s of the paper's air, 4.319)."""
    assert main(PARAMS + ["--temperature", "250"]) == 0
    out = capsys.readouterr().out
    assert "gas: dry air (ideal gas, Sutherland's law), p0 = 101325 Pa, T0 = 250 K" in out
    # air at 250 K and 1 atm: rho = p / (R T), mu = 159.6e-7 Pa s (tables)
    s_table = 3e-3 * math.sqrt(101325 / (287.05 * 250) * 2 * math.pi * 5 / 159.6e-7)
    assert shear_wave_number(out) == pytest.approx(s_table, rel=5e-3)
    assert abs(shear_wave_number(out) - 4.319) > 0.5


def test_pressure_alone_is_air_at_288_k(capsys):
    assert main(PARAMS + ["--pressure", "101325"]) == 0
    out = capsys.readouterr().out
    assert "p0 = 101325 Pa, T0 = 288.15 K" in out
    # air at 288.15 K and 1 atm: rho = p / (R T) = 1.225 kg/m^3, mu = 1.789e-5 Pa s (ISA)
    assert shear_wave_number(out) == pytest.approx(
        3e-3 * math.sqrt(101325 / (287.05 * 288.15) * 2 * math.pi * 5 / 1.789e-5), rel=5e-3)


@pytest.mark.parametrize(("args", "needles"), [
    (["--temperature", "0"], ["--temperature must be a finite number > 0 K",
                              "valid range (0, inf) K", "got 0"]),
    (["--temperature", "-10", "--pressure", "1e5"], ["--temperature", "K", "got -10"]),
    (["--pressure", "0"], ["--pressure must be a finite number > 0 Pa", "got 0"]),
])
def test_bad_gas_options_are_refused(capsys, args, needles):
    assert main(PARAMS + args) == 2
    one_line_error(capsys, "narrowgap parameters: error: ", *needles)


@pytest.mark.parametrize(("option", "value", "unit"), [
    ("--gap-mm", "-1", "mm"),
    ("--gap-mm", "0", "mm"),
    ("--frequency", "nan", "Hz"),
    ("--frequency", "-5", "Hz"),
    ("--half-length-mm", "inf", "mm"),
])
def test_bad_numbers_name_the_option_and_its_unit(capsys, option, value, unit):
    args = {"--frequency": "5", "--gap-mm": "3", "--half-length-mm": "500"}
    args[option] = value
    argv = ["parameters"] + [x for kv in args.items() for x in kv]
    assert main(argv) == 2
    err = one_line_error(capsys, f"{option} must be a finite number > 0 {unit} ",
                         f"got {value}")
    # not the internal parameter in metres ("h0 must be > 0 m ..., got -0.001")
    assert "h0 must be" not in err and "-0.001" not in err


def test_a_word_for_a_number_is_one_line_too(capsys):
    with pytest.raises(SystemExit) as e:
        main(["parameters", "--frequency", "5", "--gap-mm", "abc"])
    assert e.value.code == 2
    one_line_error(capsys, "narrowgap parameters: error: argument --gap-mm: invalid float "
                           "value: 'abc'")


def test_reproduce_bad_options(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["reproduce", "--out", "", "--quiet"]) == 2
    one_line_error(capsys, "narrowgap reproduce: error: --out must name a directory",
                   "got ''")
    assert main(["reproduce", "--n-sweep", "1", "--quiet"]) == 2
    one_line_error(capsys, "--n-sweep must be an integer >= 2", "got 1")
    assert list(tmp_path.iterdir()) == []
    # a directory that cannot be created is a bad option (2), found before any computing
    assert main(["reproduce", "--out", "/proc/no-such-dir", "--quiet"]) == 2
    one_line_error(capsys, "narrowgap reproduce: error: --out /proc/no-such-dir: cannot "
                           "create a directory in /proc")
    (tmp_path / "a_file").write_text("")
    assert main(["reproduce", "--out", "a_file/sub", "--quiet"]) == 2
    one_line_error(capsys, "a_file is a file, not a directory")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]  # no probe left


def test_reproduce_passes_overwrite(monkeypatch):
    calls = []
    monkeypatch.setattr(reproduce, "run", lambda *a, **k: calls.append((a, k)))
    assert main(["reproduce", "--out", "d", "--quiet", "--overwrite", "--n-sweep", "5",
                 "--workers", "1"]) == 0
    assert calls == [(("d",), {"progress": False, "n_sweep": 5, "overwrite": True,
                               "workers": 1})]
    assert main(["reproduce", "--out", "d"]) == 0
    assert calls[1][1] == {"progress": True, "n_sweep": 30, "overwrite": False,
                           "workers": None}


def test_ctrl_c_is_one_line_and_exit_code_130(monkeypatch, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(reproduce, "run", interrupted)
    assert no_escape(["reproduce", "--out", "somewhere", "--quiet"]) == cli.EXIT_INTERRUPTED
    assert cli.EXIT_INTERRUPTED == 130
    assert capsys.readouterr().err == ("narrowgap reproduce: interrupted; nothing written to "
                                       "somewhere (what it held before is unchanged)\n")
    monkeypatch.setattr("skfem_narrowgap.physics.parameters.dimensionless_parameters",
                        interrupted)
    assert no_escape(PARAMS) == 130
    assert capsys.readouterr().err == "narrowgap parameters: interrupted\n"


def test_the_command_sets_blas_threads_unless_the_user_did():
    """The CLI's work is sparse LU: BLAS threads default to 1 before numpy loads; a value
    the user set stays."""
    import os
    import subprocess
    import sys

    code = ("import os; from skfem_narrowgap import cli; "
            "cli.main(['parameters', '--frequency', '5', '--gap-mm', '3']); "
            "print('THREADS', os.environ['OPENBLAS_NUM_THREADS'], os.environ['OMP_NUM_THREADS'])")
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True).stdout
    assert "THREADS 1 1" in out
    env["OMP_NUM_THREADS"] = "2"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True).stdout
    assert "THREADS 1 2" in out
