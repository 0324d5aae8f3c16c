"""Inputs of the coupled harmonic response (coupled/loads.py, response.py, panel.py): loads off
the plate and with a zero or NaN amplitude fail when they are given, naming the field; points
as (2, k) arrays or lists of (x, y); the validity warnings point at the user's line.

References independent of the code under test: plane geometry of the square [-0.5, 0.5]^2,
the plate basis's own ``basis.probes`` (scikit-fem), the dimensionless numbers
``k = 2 pi f h0 / c0`` and ``Kn = mean free path / h0`` from the gas constants.
"""

import inspect
import math
import warnings

import numpy as np
import pytest

from skfem_narrowgap._checks import ModelValidityWarning
from skfem_narrowgap.coupled.loads import BaseMotion, OuterPressure, PointForce
from skfem_narrowgap.coupled.panel import CoupledPanel
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.meshes.checks import MeshWarning
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.physics.gas import PAPER_AIR

HALF = 0.5  # m: plate and gap [-0.5, 0.5]^2
BCS = {"left": "simply_supported", "right": "simply_supported"}


def _line() -> int:
    """The caller's line number."""
    return inspect.currentframe().f_back.f_lineno


@pytest.fixture
def panel(panel_material):
    """``panel(h0=3e-3, plate_half=HALF, n=4)``: a plate of the paper's material on
    [-plate_half, plate_half]^2 over a gap on [-HALF, HALF]^2, n x n cells each."""

    def make(h0=3e-3, plate_half=HALF, n=4):
        mesh = rectangle_mesh(HALF, HALF, n, n)
        return CoupledPanel(Plate(rectangle_mesh(plate_half, plate_half, n, n), panel_material),
                            BCS, GapFE(mesh, h0=h0))

    return make


def recorded(call, category):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = call()
    return result, [w for w in caught if issubclass(w.category, category)]


# ---------------------------------------------------------------- 1. a point force off the plate
def test_point_force_off_the_plate_names_the_point_and_distance(panel):
    system = panel()
    with pytest.raises(ValueError) as err:
        system.harmonic_response([5.0], PointForce((0.8, 0.1)))
    text = str(err.value)
    assert text.startswith("PointForce.xy = (0.8, 0.1) m lies outside the mesh of plate 0, "
                           "0.3 m from it")
    assert "x in [-0.5, 0.5] m and y in [-0.5, 0.5] m" in text
    assert "Point is outside of the mesh" not in text


def test_point_force_on_the_edge_up_to_round_off_is_applied_there(panel):
    system = panel()
    on = system.load_vector(PointForce((HALF, 0.1)))
    near = system.load_vector(PointForce((HALF + 1e-12, 0.1)))
    np.testing.assert_allclose(near, on, atol=1e-12)


# ---------------------------------------------------------------- 2. zero and NaN amplitudes
@pytest.mark.parametrize("make, field", [
    (lambda a: PointForce((0.1, 0.1), amplitude=a), "PointForce.amplitude"),
    (lambda a: BaseMotion(a), "BaseMotion.amplitude"),
    (lambda a: OuterPressure(a), "OuterPressure.p"),
])
@pytest.mark.parametrize("value", [0.0, 0, 0j, math.nan, complex(math.nan, 1.0), math.inf])
def test_zero_or_nonfinite_amplitude_fails_at_construction(make, field, value):
    with pytest.raises(ValueError) as err:
        make(value)
    text = str(err.value)
    assert text.startswith(f"{field} must be a finite, nonzero number")
    assert f"got {value!r}" in text and "< inf" in text  # the value and the valid range


@pytest.mark.parametrize("make, field", [
    (lambda a: PointForce((0.1, 0.1), amplitude=a), "PointForce.amplitude"),
    (lambda a: BaseMotion(a), "BaseMotion.amplitude"),
    (lambda a: OuterPressure(a), "OuterPressure.p"),
])
@pytest.mark.parametrize("value", ["1", True, None])
def test_amplitude_that_is_no_number_is_a_type_error(make, field, value):
    with pytest.raises(TypeError, match=rf"^{field} must be a number"):
        make(value)


def test_complex_amplitudes_stay_allowed_and_divide_the_response(panel):
    system = panel()
    f = [5.0, 12.0]
    unit = system.harmonic_response(f, PointForce((0.1, 0.1)), plate_points=[(0.2, 0.0)])
    amp = 2.0 * np.exp(0.3j)
    phased = system.harmonic_response(f, PointForce((0.1, 0.1), amplitude=amp),
                                      plate_points=[(0.2, 0.0)])
    np.testing.assert_allclose(phased.w[0], amp * unit.w[0], rtol=1e-12)
    np.testing.assert_allclose(phased.transfer(), unit.transfer(), rtol=1e-12)
    assert np.all(np.isfinite(phased.transfer()))
    OuterPressure(-3.0 + 1j), BaseMotion(1e-3j), OuterPressure(lambda x, y: 0.0 * x)


def test_point_force_xy_checked_at_construction():
    with pytest.raises(ValueError, match=r"PointForce.xy must be a point \(x, y\)"):
        PointForce((0.1, 0.1, 0.0))
    with pytest.raises(ValueError, match="PointForce.xy must be finite"):
        PointForce((0.1, math.nan))


# ---------------------------------------------------------------- 3. points: two forms
def test_plate_and_pressure_points_as_lists_of_pairs(panel):
    system = panel()
    xs, ys = [0.1, -0.3, 0.45], [0.2, 0.05, -0.4]
    pairs = list(zip(xs, ys, strict=True))
    f, load = [5.0, 11.0], PointForce((0.1, 0.1))
    rows = system.harmonic_response(f, load, plate_points=np.array([xs, ys]),
                                    pressure_points=np.array([xs, ys]), fields=False)
    listed = system.harmonic_response(f, load, plate_points=pairs, pressure_points=pairs,
                                      fields=False)
    np.testing.assert_array_equal(listed.w[0], rows.w[0])
    np.testing.assert_array_equal(listed.p, rows.p)
    assert listed.w[0].shape == (2, 3) and listed.p.shape == (2, 3)
    one = system.harmonic_response(f, load, plate_points=[(0.1, 0.2)], fields=False)
    np.testing.assert_array_equal(one.w[0][:, 0], rows.w[0][:, 0])


def test_a_2_by_2_array_is_rows_x_and_y_a_list_of_two_tuples_two_points(panel):
    system = panel()
    plate = system.plates[0]
    f, load = [7.0], PointForce((0.1, 0.1))
    r = system.harmonic_response(f, load, fields=True)
    U = r.displacement[0][0]
    a = np.array([[0.1, 0.2], [0.3, 0.4]])
    as_rows = system.harmonic_response(f, load, plate_points=a, fields=False).w[0][0]
    as_pairs = system.harmonic_response(f, load, plate_points=[(0.1, 0.2), (0.3, 0.4)],
                                        fields=False).w[0][0]
    np.testing.assert_allclose(as_rows, plate.basis.probes(a) @ U, rtol=1e-12)  # (0.1, 0.3)...
    np.testing.assert_allclose(as_pairs, plate.basis.probes(a.T) @ U, rtol=1e-12)  # (0.1, 0.2)


def test_a_stack_takes_one_set_of_points_per_plate_in_either_form(panel_material):
    mesh = rectangle_mesh(HALF, HALF, 4, 4)
    stack = CoupledPanel(Plate(mesh, panel_material), BCS, GapFE(mesh, h0=6e-3),
                         lower=Plate(mesh, panel_material), lower_bcs=BCS)
    f, load = [6.0], PointForce((0.1, 0.1))
    a = stack.harmonic_response(f, load, plate_points=[[(0.2, 0.1)], np.array([[0.0], [0.3]])],
                                fields=False)
    b = stack.harmonic_response(f, load, plate_points=[np.array([[0.2], [0.1]]), [(0.0, 0.3)]],
                                fields=False)
    np.testing.assert_array_equal(a.w[0], b.w[0])
    np.testing.assert_array_equal(a.w[1], b.w[1])
    with pytest.raises(ValueError, match=r"plate_points\[0\] must have shape \(2, k\).*for one "
                                         r"point write \[\(x, y\)\]"):
        stack.harmonic_response(f, load, plate_points=[(0.2, 0.1), (0.0, 0.3)])


def test_points_off_their_mesh_and_bad_shapes(panel):
    system = panel()
    load = PointForce((0.1, 0.1))
    with pytest.raises(ValueError, match=r"^plate_points\[1\] = \(0\.6, 0\) m lies outside the "
                                         r"plate mesh, 0\.1 m from it"):
        system.harmonic_response([5.0], load, plate_points=[(0.1, 0.1), (0.6, 0.0)])
    with pytest.raises(ValueError, match=r"^pressure_points = \(0, -0\.7\) m lies outside the "
                                         r"gap mesh, 0\.2 m from it"):
        system.harmonic_response([5.0], load, pressure_points=[(0.0, -0.7)])
    with pytest.raises(ValueError, match=r"pressure_points must have shape \(2, k\)"):
        system.harmonic_response([5.0], load, pressure_points=[0.0, 0.0])
    with pytest.raises(TypeError, match="frequency_hz must be a number"):
        system.harmonic_response("5", load)


# ---------------------------------------------------------------- 5. validity warnings
def test_harmonic_response_warns_once_for_a_reduced_frequency_of_5e4(panel):
    h0, f_hz = 2.7e-3, 1e9
    k = 2 * np.pi * f_hz * h0 / PAPER_AIR.speed_of_sound  # 4.99e4
    system = panel(h0=h0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        line = _line() + 1
        system.harmonic_response([10.0, 1e6, f_hz], PointForce((0.1, 0.1)), fields=False)
    validity = [w for w in caught if issubclass(w.category, ModelValidityWarning)]
    assert len(validity) == 1  # once per call, not per frequency
    w = validity[0]
    assert w.filename == __file__ and w.lineno == line
    assert str(w.message).startswith(f"reduced frequency k = omega h0 / c0 = {k:.3g} exceeds "
                                     "0.1 (f = 1e+09 Hz, h0 = 0.0027 m")
    _, quiet = recorded(lambda: system.harmonic_response([10.0, 100.0], PointForce((0.1, 0.1)),
                                                         fields=False), ModelValidityWarning)
    assert quiet == []


def test_coupled_panel_warns_for_a_plate_mesh_in_mm_under_a_gap_in_m(panel_material, panel):
    gap = GapFE(rectangle_mesh(HALF, HALF, 4, 4), h0=3e-3)
    in_mm = Plate(rectangle_mesh(500.0, 500.0, 4, 4), panel_material)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        line = _line() + 1
        CoupledPanel(in_mm, None, gap)
    scales = [w for w in caught if issubclass(w.category, MeshWarning)]
    assert len(scales) == 1
    assert scales[0].filename == __file__ and scales[0].lineno == line
    assert "differ in size by a factor 1e+03" in str(scales[0].message)
    _, quiet = recorded(lambda: panel(), MeshWarning)
    assert quiet == []


def test_lower_plate_in_mm_warns_too(panel_material):
    mesh = rectangle_mesh(HALF, HALF, 4, 4)
    _, scales = recorded(lambda: CoupledPanel(
        Plate(mesh, panel_material), None, GapFE(mesh, h0=6e-3),
        lower=Plate(rectangle_mesh(500.0, 500.0, 4, 4), panel_material)), MeshWarning)
    assert len(scales) == 1


def test_with_gap_parameters_warns_for_knudsen_66_at_the_callers_line(panel):
    system = panel()
    kn = PAPER_AIR.mean_free_path() / 1e-9
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        line = _line() + 1
        thin = system.with_gap_parameters(h0=1e-9)
    validity = [w for w in caught if issubclass(w.category, ModelValidityWarning)]
    assert len(validity) == 1
    assert validity[0].filename == __file__ and validity[0].lineno == line
    assert str(validity[0].message).startswith(f"Knudsen number = mean free path / h0 = "
                                               f"{kn:.3g} exceeds 0.01")
    assert thin.fingerprint == system.fingerprint


def test_with_gap_parameters_rebuilt_for_veijola_warns_at_the_callers_line(panel_material):
    mesh = rectangle_mesh(HALF, HALF, 4, 4)
    system = CoupledPanel(Plate(mesh, panel_material), BCS,
                          GapFE(mesh, h0=3e-3, open=(), end_correction={"perimeter": "veijola"}))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        line = _line() + 1
        thin = system.with_gap_parameters(h0=1e-9)
    validity = [w for w in caught if issubclass(w.category, ModelValidityWarning)]
    assert [(w.filename, w.lineno) for w in validity] == [(__file__, line)]
    assert "Knudsen number" in str(validity[0].message)
    assert thin.gap is not system.gap and thin.fingerprint == system.fingerprint
