"""The outer air as split-form operator terms (:mod:`skfem_narrowgap.coupled.radiation_terms`),
against the dense Rayleigh-integral load of :class:`BaffledRadiation` added to the plate rows
of the coupled matrix (the independent route: no projection, no series, no auxiliary
unknowns)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from skfem_narrowgap import CoupledPanel, GapFE, Plate, coupled_modes
from skfem_narrowgap.coupled.loads import BaseMotion, PointForce
from skfem_narrowgap.coupled.radiation_terms import OuterRadiation
from skfem_narrowgap.coupled.stack import PanelStack
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.outer_air.baffled import BaffledRadiation

LX, LY = 0.8375, 0.625
SUPPORTS = {"left": "simply_supported", "right": "simply_supported"}


def _dense(panel, rad: BaffledRadiation, omega: float, i: int = 0) -> sp.csc_matrix:
    """The panel's matrix without radiation terms plus the dense D(omega) in plate i's rows."""
    n_aux = sum(b.m for b in panel.radiation)
    plain = panel.operator.matrix(omega)[: panel.n - n_aux, : panel.n - n_aux].toarray()
    f = panel.free[i]
    s = panel.offsets[i]
    plain[s:s + len(f), s:s + len(f)] += rad.matrix(omega)[np.ix_(f, f)]
    return plain


@pytest.fixture(scope="module")
def panel_in_air(panel_material):
    mesh = rectangle_mesh(LX, LY, 4, 4)
    plate = Plate(mesh, panel_material)
    n_free = len(plate.dof_basis.complement_dofs(plate.dofs_for(SUPPORTS)))
    panel = CoupledPanel(plate, SUPPORTS, GapFE(mesh, h0=10e-3),
                         outer_air=OuterRadiation(0, n_modes=n_free, n_terms=8))
    return panel, BaffledRadiation(plate)


@pytest.mark.parametrize("f_hz", [3.0, 11.0, 19.0])
@pytest.mark.slow
def test_all_modes_equal_the_dense_radiation_load(panel_in_air, f_hz):
    """With every vacuum mode the projection is exact; the series of 8 terms is within its
    bound (k r_max)^9 / 9! = 3e-7 at 19 Hz (r_max = 2.09 m)."""
    panel, rad = panel_in_air
    om = 2 * np.pi * f_hz
    load = PointForce((0.3, 0.2))
    b = panel.load_vector(load, om)
    x = panel.operator.solve(om, b)
    n_aux = panel.radiation[0].m
    x_dense = np.linalg.solve(_dense(panel, rad, om), b[: panel.n - n_aux])
    err = np.linalg.norm(x[: panel.n - n_aux] - x_dense) / np.linalg.norm(x_dense)
    bound = BaffledRadiation.series_error_bound(om, rad.speed_of_sound, 2.09, 8)
    assert err < max(10 * bound, 1e-10), (err, bound)


def test_modes_with_the_outer_air_solve_the_dense_problem(panel_in_air):
    panel, rad = panel_in_air
    m = coupled_modes(panel, 2)
    plain = coupled_modes(CoupledPanel(panel.plates[0], SUPPORTS, panel.gap), 2)
    assert np.all(m.frequency_hz < plain.frequency_hz)  # the outer air's mass lowers them
    n_aux = panel.radiation[0].m
    for k in range(2):
        x = panel.join([m.plate_shapes[0][:, k]], m.pressure_shapes[:, k])[: panel.n - n_aux]
        T = _dense(panel, rad, m.omega[k])
        assert np.linalg.norm(T @ x) < 1e-7 * np.linalg.norm(T) * np.linalg.norm(x)


def test_base_motion_sees_the_absolute_face_motion(panel_in_air):
    """Under base motion the whole radiating face moves absolutely, its supported DOFs with
    the base: relative coordinates carry the load D r a on the plate rows, ``(T + D) u_rel =
    omega^2 a M r - a D_f: r`` with the free rows of D times the rigid translation of ALL the
    plate's DOFs (the supported ones' part is 18 % of it on this 4 x 4 panel)."""
    panel, rad = panel_in_air
    om, a = 2 * np.pi * 7.0, 1e-3
    x = panel.operator.solve(om, panel.load_vector(BaseMotion(a), om))
    n_aux = panel.radiation[0].m
    plain = CoupledPanel(panel.plates[0], SUPPORTS, panel.gap)
    b = plain.load_vector(BaseMotion(a), om)
    f = panel.free[0]
    b[: len(f)] -= a * (rad.matrix(om)[f] @ panel.rigid_modes[0])
    x_dense = np.linalg.solve(_dense(panel, rad, om), b)
    assert np.linalg.norm(x[: panel.n - n_aux] - x_dense) < 1e-8 * np.linalg.norm(x_dense)


def test_a_few_modes_converge_to_all(panel_in_air):
    plate, gap = panel_in_air[0].plates[0], panel_in_air[0].gap
    f = [4.0, 9.0, 15.0]
    ref = panel_in_air[0]
    w_ref = ref.harmonic_response(f, PointForce((0.3, 0.2)), plate_points=[(0.3, 0.2)],
                                  method="direct").w[0]
    errors = []
    for n_modes in (3, 10, 30):
        p = CoupledPanel(plate, SUPPORTS, gap,
                         outer_air=OuterRadiation(0, n_modes=n_modes, n_terms=8))
        w = p.harmonic_response(f, PointForce((0.3, 0.2)), plate_points=[(0.3, 0.2)],
                                method="direct").w[0]
        errors.append(np.max(np.abs(w - w_ref)) / np.max(np.abs(w_ref)))
    assert errors[0] > errors[1] > errors[2] and errors[2] < 1e-3, errors


@pytest.mark.parametrize("load", ["force", "base"])
@pytest.mark.slow
def test_a_stack_radiates_from_its_outer_panel(load, panel_material):
    """Two panels over a wall, the outer one radiating (all its modes, 8 series terms):
    against the dense Rayleigh load in the outer plate's rows of the stack without radiation
    terms; a base motion loads them with D_f: r a (all DOFs of the outer plate move)."""
    mesh = rectangle_mesh(LX, LY, 4, 4)
    plates = [Plate(mesh, panel_material) for _ in range(2)]
    gaps = [GapFE(mesh, h0=5e-3), GapFE(mesh, h0=8e-3)]
    bare = PanelStack(plates, SUPPORTS, gaps, loss_factor=0.01)
    n_free = len(bare.free[1])
    loud = PanelStack(plates, SUPPORTS, gaps, loss_factor=0.01,
                      outer_air=OuterRadiation(plate=1, n_modes=n_free, n_terms=8))
    rad = BaffledRadiation(plates[1])
    om, a = 2 * np.pi * 9.0, 1e-3
    ld = PointForce((0.3, 0.2), plate=0) if load == "force" else BaseMotion(a)
    x = loud.operator.solve(om, loud.load_vector(ld, om))
    b = bare.load_vector(ld, om)
    T = bare.operator.matrix(om).toarray()
    f, s0 = bare.free[1], bare.offsets[1]
    rows = slice(s0, s0 + len(f))
    D = rad.matrix(om)
    T[rows, rows] += D[np.ix_(f, f)]
    if load == "base":
        b[rows] -= a * (D[f] @ bare.rigid_modes[1])
    x_dense = np.linalg.solve(T, b)
    assert np.linalg.norm(x[:bare.n] - x_dense) < 1e-9 * np.linalg.norm(x_dense)


@pytest.mark.parametrize(("kwargs", "match"), [({"plate": -1}, "plate must be an integer"),
                                               ({"n_modes": 0}, "n_modes"),
                                               ({"n_terms": 1.5}, "n_terms")])
def test_outer_radiation_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        OuterRadiation(**kwargs)


def test_outer_radiation_on_a_missing_plate(panel_material):
    mesh = rectangle_mesh(LX, LY, 4, 4)
    with pytest.raises(ValueError, match=r"OuterRadiation.plate must be an index in \[0, 0\]"):
        CoupledPanel(Plate(mesh, panel_material), SUPPORTS, GapFE(mesh, h0=5e-3),
                     outer_air=OuterRadiation(plate=1))


def test_an_unbaffled_face_adds_its_free_space_mass(panel_in_air):
    """``free_face``: the plate rows gain ``-omega^2 M_f``, M_f one face's added mass in free
    space (:meth:`FreePlate.face_mass_matrix`); with every mode, the same as adding the dense
    matrix to the coupled system, and a smaller load than the baffle's (a lower frequency
    shift)."""
    from skfem_narrowgap.fe.outer_air.unbaffled import FreePlate, graded_rectangle_mesh

    panel, rad = panel_in_air
    plate = panel.plates[0]
    face = FreePlate(graded_rectangle_mesh(LX, LY, 8))
    n_free = len(panel.free[0])
    free = CoupledPanel(plate, SUPPORTS, panel.gap,
                        outer_air=OuterRadiation(0, n_modes=n_free, free_face=face))
    om = 2 * np.pi * 6.0
    b = free.load_vector(PointForce((0.3, 0.2)), om)
    x = free.operator.solve(om, b)
    n = free.n - free.radiation[0].m
    T = free.operator.matrix(om)[:n, :n].toarray()
    f = free.free[0]
    T[:len(f), :len(f)] -= om**2 * face.face_mass_matrix(plate)[np.ix_(f, f)]
    x_dense = np.linalg.solve(T, b[:n])
    assert np.linalg.norm(x[:n] - x_dense) < 1e-10 * np.linalg.norm(x_dense)
    f_free = coupled_modes(free, 1).frequency_hz[0]
    f_baffled = coupled_modes(panel, 1).frequency_hz[0]
    f_bare = coupled_modes(CoupledPanel(plate, SUPPORTS, panel.gap), 1).frequency_hz[0]
    assert f_baffled < f_free < f_bare
