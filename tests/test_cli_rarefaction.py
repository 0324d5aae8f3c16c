"""Rarefaction through the command line (``narrowgap parameters --rarefaction``), against an
independent route: the Reynolds slip factor ``1 + 6 Kn`` computed from the printed s and Kn.
"""

from __future__ import annotations

import re

from skfem_narrowgap.cli import main


def test_parameters_command_with_slip(capsys):
    assert main(["parameters", "--frequency", "20", "--gap-mm", "0.01",
                 "--rarefaction", "slip"]) == 0
    out = capsys.readouterr().out
    assert "rarefaction: slip" in out
    s = float(re.search(r"shear wave number s = (\S+)", out).group(1))
    kn = float(re.search(r"Knudsen = (\S+)", out).group(1))
    b = complex(re.search(r"reynolds: B = (\S+),", out).group(1))
    assert abs(b.imag - s**2 / 12 * (1 + 6 * kn)) <= 2e-3 * b.imag  # printed to 3-6 digits


def test_parameters_command_transition_is_reynolds_only(capsys):
    assert main(["parameters", "--frequency", "20", "--gap-mm", "0.01",
                 "--rarefaction", "transition"]) == 0
    out = capsys.readouterr().out
    assert "viscothermal: (the transition model applies to the Reynolds model only)" in out
    assert re.search(r"reynolds: B = \S+", out)
