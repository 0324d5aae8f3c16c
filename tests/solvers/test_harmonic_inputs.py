"""The checks of a sweep's frequencies and tolerance (solvers/harmonic.py), and the harmonic
response that uses them: a frequency whose omega^2 underflows or overflows, a tolerance out
of range whatever the method, and a sweep beyond the size limit are refused naming the
argument, its value and the valid range."""

from __future__ import annotations

import numpy as np
import pytest

from skfem_narrowgap import CoupledPanel, GapFE, Plate, PlateMaterial, PointForce, rectangle_mesh
from skfem_narrowgap._checks import SizeLimitError
from skfem_narrowgap.solvers.harmonic import check_frequencies, check_tolerance


@pytest.fixture(scope="module")
def panel():
    mesh = rectangle_mesh(0.5, 0.4, 3, 3)
    plate = Plate(mesh, PlateMaterial.isotropic(70e9, 0.3, 2e-3, 2700.0))
    return CoupledPanel(plate, {"left": "clamped"}, GapFE(mesh, h0=3e-3))


@pytest.mark.parametrize("f, message", [
    ([1e-300], r"frequency_hz = 1e-300 Hz is not valid: valid range \[1e-50, 1e\+50\] Hz "
               r"\(outside it omega\^2 underflows or overflows"),
    ([5.0, 1e300], r"frequency_hz\[1\] = 1e\+300 Hz is not valid: valid range"),
    ([5.0, -1.0], r"frequency_hz must be > 0 Hz"),
])
def test_frequencies_out_of_range(panel, f, message):
    with pytest.raises(ValueError, match=message):
        panel.harmonic_response(f, PointForce((0.1, 0.1)))


@pytest.mark.parametrize("n", [1, 9])  # direct below 8 frequencies, reduced from 8 on
def test_a_bad_tolerance_is_refused_whatever_the_method(panel, n):
    with pytest.raises(ValueError, match=r"tol must be a number in \(0, 0.01\] \(relative\), "
                                         r"got -1"):
        panel.harmonic_response(np.linspace(5.0, 10.0, n), PointForce((0.1, 0.1)), tol=-1)


def test_the_checks_alone(monkeypatch):
    assert check_frequencies("f", 5).tolist() == [5.0]
    with pytest.raises(TypeError, match="f must be a number"):
        check_frequencies("f", "5")
    with pytest.raises(TypeError, match="tol must be a number"):
        check_tolerance("tol", True)
    assert check_tolerance("tol", 1e-3) == 1e-3
    monkeypatch.setenv("NARROWGAP_MAX_SIZE", "4")
    with pytest.raises(SizeLimitError, match="f gives 5 frequencies, more than the limit of 4"):
        check_frequencies("f", np.arange(1.0, 6.0))
