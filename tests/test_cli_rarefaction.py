"""Rarefaction through the command line (``narrowgap parameters --rarefaction``), against an
independent route: the Reynolds slip factor ``1 + 6 Kn`` computed from the printed s and Kn.
"""

from __future__ import annotations

import re

from skfem_narrowgap.cli import main


def _parameters(capsys, *options: str) -> str:
    """What ``narrowgap parameters OPTIONS`` prints (it must exit 0)."""
    assert main(["parameters", *options]) == 0
    return capsys.readouterr().out


def test_parameters_command_with_slip(capsys):
    out = _parameters(capsys, "--frequency", "20", "--gap-mm", "0.01", "--rarefaction", "slip")
    assert "rarefaction: slip" in out
    s = float(re.search(r"shear wave number s = (\S+)", out).group(1))
    kn = float(re.search(r"Knudsen = (\S+)", out).group(1))
    b = complex(re.search(r"reynolds: B = (\S+),", out).group(1))
    assert abs(b.imag - s**2 / 12 * (1 + 6 * kn)) <= 2e-3 * b.imag  # printed to 3-6 digits


def test_parameters_command_transition_is_reynolds_only(capsys):
    out = _parameters(capsys, "--frequency", "20", "--gap-mm", "0.01", "--rarefaction",
                      "transition")
    assert "viscothermal: (the transition model applies to the Reynolds model only)" in out
    assert re.search(r"reynolds: B = \S+", out)


def test_parameters_warnings_speak_in_options(capsys):
    """The library's advice (``rarefaction='transition'``, ``model='reynolds'``) comes in
    the command line's words."""
    out = _parameters(capsys, "--frequency", "5", "--gap-mm", "0.01", "--pressure", "1000")
    warning = next(line for line in out.splitlines() if line.startswith("warning: Knudsen"))
    assert "--rarefaction transition with the reynolds model" in warning
    assert "rarefaction='" not in out and "model='" not in out


def test_half_length_is_in_millimetres_like_the_gap(capsys):
    """--half-length-mm, as --gap-mm: 3 mm over 490 mm is a narrowness of 3 / 490."""
    out = _parameters(capsys, "--frequency", "5", "--gap-mm", "3", "--half-length-mm", "490")
    assert "l_x = 490 mm" in out
    g = float(re.search(r"narrowness\s+g = (\S+)", out).group(1))
    assert abs(g - 3 / 490) < 1e-6 * g
