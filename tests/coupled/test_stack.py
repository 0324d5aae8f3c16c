"""Stacks of panels (:class:`~skfem_narrowgap.coupled.stack.PanelStack`): N plates, N gaps,
hold-downs.

Checked against the two-plate model of :class:`CoupledPanel` (the same problem, another
numbering), against a chain of rigid panels whose gap loads come from the analytical series
(independent of the finite element gap), and for bad input.
"""

from __future__ import annotations

import numpy as np
import pytest
import skfem

from skfem_narrowgap import CoupledPanel, GapFE, Plate, coupled_modes
from skfem_narrowgap.coupled.loads import BaseMotion, OuterPressure, PointForce
from skfem_narrowgap.coupled.stack import HoldDowns, PanelStack
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates.material import PlateMaterial
from skfem_narrowgap.reference.analytical import translating_panel_force

LX, LY = 0.8375, 0.625
SUPPORTS = {"left": "simply_supported", "right": "simply_supported"}
CORNERS = [(-LX, -LY), (LX, -LY), (LX, LY), (-LX, LY)]


@pytest.fixture(scope="module")
def two_ways(panel_material):
    """Two panels over one 10 mm gap, as today's stacked pair and as a stack without a wall."""
    mesh = rectangle_mesh(LX, LY, 8, 8)
    upper, lower = Plate(mesh, panel_material), Plate(mesh, panel_material)
    lower.add_point_mass((0.2, 0.1), 0.4)  # unequal panels: a base motion squeezes the gap
    gap = GapFE(mesh, h0=10e-3)
    pair = CoupledPanel(upper, SUPPORTS, gap, lower=lower, lower_bcs=SUPPORTS)
    stack = PanelStack([lower, upper], SUPPORTS, [gap], wall=False)
    return pair, stack


def test_two_panel_stack_equals_the_stacked_pair_modes(two_ways):
    pair, stack = two_ways
    a, b = coupled_modes(pair, 3), coupled_modes(stack, 3)
    assert np.max(np.abs(a.omega - b.omega) / np.abs(a.omega)) < 1e-10
    # plate 0 of the pair is plate 1 of the stack; the shapes agree up to the sign that
    # "largest w real positive" picks between two plates moving equally (anti-phase modes)
    for k in range(3):
        u = np.concatenate([a.plate_shapes[0][:, k], a.plate_shapes[1][:, k]])
        v = np.concatenate([b.plate_shapes[1][:, k], b.plate_shapes[0][:, k]])
        phase = np.vdot(v, u) / abs(np.vdot(v, u))
        assert abs(abs(phase.real) - 1) < 1e-12
        assert np.linalg.norm(u - phase * v) < 1e-8 * np.linalg.norm(u)


@pytest.mark.parametrize("load", ["force", "outer", "base"])
def test_two_panel_stack_equals_the_stacked_pair_response(two_ways, load):
    pair, stack = two_ways
    f = np.linspace(2.0, 40.0, 12)
    pts = [(0.3, 0.2), (-0.5, 0.1)]
    loads = {"force": (PointForce((0.3, 0.2), plate=0), PointForce((0.3, 0.2), plate=1)),
             # the pair's upper plate and the stack's plate 1 both have their outer face in +z
             "outer": (OuterPressure(50.0, plate=0), OuterPressure(50.0, plate=1)),
             "base": (BaseMotion(1e-3), BaseMotion(1e-3))}[load]
    ra = pair.harmonic_response(f, loads[0], plate_points=[pts, pts], pressure_points=pts,
                                method="direct")
    rb = stack.harmonic_response(f, loads[1], plate_points=[pts, pts], pressure_points=pts,
                                 method="direct")
    for i, j in ((0, 1), (1, 0)):
        assert np.max(np.abs(ra.w[i] - rb.w[j])) < 1e-10 * np.max(np.abs(ra.w[i]))
    assert np.max(np.abs(ra.p - rb.p)) < 1e-10 * np.max(np.abs(ra.p))


def test_one_plate_stack_is_the_panel_over_a_wall(panel_material):
    mesh = rectangle_mesh(LX, LY, 6, 6)
    plate, gap = Plate(mesh, panel_material), GapFE(mesh, h0=5e-3)
    a = coupled_modes(CoupledPanel(plate, SUPPORTS, gap), 2)
    b = coupled_modes(PanelStack([plate], SUPPORTS, [gap]), 2)
    assert np.max(np.abs(a.omega - b.omega) / np.abs(a.omega)) < 1e-12


# ------------------------------------------------------------------ a chain of rigid panels
HALF = (0.5, 0.4)            # m
MU = 5.0                     # kg/m^2: 4 kg per panel
K_INTERFACE = [4e5, 3e5, 2e5]  # N/m, base-0, 0-1, 1-2 (four springs of a quarter each)
H0 = [5e-3, 8e-3, 12e-3]     # m, gap 0 (wall), 1, 2


def _rigid_chain_response(f_hz: np.ndarray) -> np.ndarray:
    """Absolute heave (m) of three rigid panels per unit base displacement: masses m on
    springs in series, gap j loading the panels above and below it by Z_j (W_above - W_below)
    with Z_j the series solution of a translating rigid panel (eq. 20)."""
    lx, ly = HALF
    m = MU * 4 * lx * ly
    out = []
    for f in f_hz:
        om = 2 * np.pi * f
        D = np.zeros((3, 3), dtype=complex)
        for i, k in enumerate(K_INTERFACE):  # interface i joins panel i - 1 (base) and i
            d = np.zeros(3)
            d[i] = 1.0
            if i:
                d[i - 1] = -1.0
            Z = complex(translating_panel_force(om, H0[i], lx, ly))
            D += (k - Z) * np.outer(d, d)
        D -= om**2 * m * np.eye(3)
        rel = np.linalg.solve(D, om**2 * m * np.ones(3))  # relative to the base
        out.append(rel + 1.0)
    return np.array(out)


def test_rigid_panel_chain_against_the_series():
    """Three stiff free panels on corner hold-down springs over a wall, gaps 5, 8, 12 mm,
    base motion: the heave at the centre against the chain of rigid masses loaded by the
    analytical gap force. The FE gap (Q2, 12 x 12) and the panels' bending (D = 1e10 N m:
    corner and centre move alike to 1e-5) are the differences; measured up to 2.4e-4 relative
    (23 frequencies 5-60 Hz through the three resonances; 8 x 8 gives 1e-3 at a peak)."""
    lx, ly = HALF
    mesh = rectangle_mesh(lx, ly, 12, 12)
    stiff = PlateMaterial.orthotropic(1e10, 1e10, 3e9, 3.5e9, MU)
    plates = [Plate(mesh, stiff) for _ in range(3)]
    gaps = [GapFE(mesh, skfem.ElementQuad2(), h0=h) for h in H0]
    corners = [(-lx, -ly), (lx, -ly), (lx, ly), (-lx, ly)]
    stack = PanelStack(plates, None, gaps,
                       hold_downs=HoldDowns(corners, [k / 4 for k in K_INTERFACE]))
    f = np.array([5.0, 12.5, 20.0, 30.0, 45.0])
    r = stack.harmonic_response(f, BaseMotion(1.0), plate_points=[[(0.0, 0.0)]] * 3,
                                fields=False, method="direct")
    fe = np.column_stack([w[:, 0] for w in r.w])
    ref = _rigid_chain_response(f)
    # relative to the largest panel motion at each frequency (one panel may sit near its
    # anti-resonance)
    err = np.max(np.abs(fe - ref), axis=1) / np.max(np.abs(ref), axis=1)
    assert np.max(err) < 1e-3, err


def test_hold_down_springs_stiff_approach_rigid_supports(panel_material):
    mesh = rectangle_mesh(LX, LY, 6, 6)
    plates = [Plate(mesh, panel_material) for _ in range(2)]
    gaps = [GapFE(mesh, h0=h) for h in (5e-3, 5e-3)]
    rigid = coupled_modes(PanelStack(plates, None, gaps, hold_downs=HoldDowns(CORNERS)), 2)
    stiff = coupled_modes(PanelStack(plates, None, gaps,
                                     hold_downs=HoldDowns(CORNERS, 1e10)), 2)
    assert np.max(np.abs(rigid.omega - stiff.omega) / np.abs(rigid.omega)) < 1e-5


def test_hold_down_force_rows(panel_material):
    mesh = rectangle_mesh(LX, LY, 4, 4)
    plates = [Plate(mesh, panel_material) for _ in range(3)]
    gaps = [GapFE(mesh, h0=5e-3) for _ in range(3)]
    stack = PanelStack(plates, None, gaps, hold_downs=HoldDowns(CORNERS, [1e5, 2e5, 3e5]))
    rows = stack.hold_down_force_rows()
    assert list(rows) == ["base-0", "0-1", "1-2"]
    assert rows["1-2"].shape == (4, 2) and np.all(rows["1-2"] == [3e5, -3e5])
    assert stack.gap_between(2) == 2
    with pytest.raises(ValueError, match="spring hold-downs"):
        PanelStack(plates, None, gaps, hold_downs=HoldDowns(CORNERS)).hold_down_force_rows()


def test_stack_pressure_fields_and_points(panel_material):
    mesh = rectangle_mesh(LX, LY, 4, 4)
    plates = [Plate(mesh, panel_material) for _ in range(2)]
    gaps = [GapFE(mesh, h0=5e-3), GapFE(mesh, h0=8e-3)]
    stack = PanelStack(plates, SUPPORTS, gaps)
    r = stack.harmonic_response([5.0, 9.0], OuterPressure(1.0, plate=1),
                                pressure_points=[[(0.0, 0.0)], [(0.0, 0.0), (0.2, 0.1)]])
    assert r.p.shape == (2, 3)
    P0, P1 = stack.split_pressure(r.pressure.T)
    probe = gaps[1].basis.probes(np.array([[0.2], [0.1]]))
    assert np.allclose(probe @ P1, r.p[:, 2], rtol=1e-12, atol=0)
    assert P0.shape[0] == gaps[0].basis.N
    with pytest.raises(ValueError, match="one set of points .* per gap"):
        stack.harmonic_response([5.0], OuterPressure(1.0, plate=1),
                                pressure_points=[(0.0, 0.0)])


@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"gaps": []}, ValueError, "needs 2 gaps"),
    ({"wall": False}, ValueError, "needs 1 gaps"),
    ({"supports": [None]}, ValueError, "one entry per plate"),
    ({"hold_downs": HoldDowns(CORNERS, [1e5, 1e5, 1e5])}, ValueError,
     "one stiffness per interface"),
    ({"hold_downs": "corners"}, TypeError, "HoldDowns"),
    ({"plates": "x"}, TypeError, "must be a non-empty sequence of structures"),
    ({"plates": Plate}, TypeError, "sequence of structures"),
    ({"supports": SUPPORTS}, ValueError, "fixed by its supports"),  # springs on an edge
])
def test_stack_bad_input(kwargs, error, match, panel_material):
    mesh = rectangle_mesh(LX, LY, 4, 4)
    args = {"plates": [Plate(mesh, panel_material) for _ in range(2)], "supports": None,
            "gaps": [GapFE(mesh, h0=5e-3), GapFE(mesh, h0=5e-3)],
            "hold_downs": HoldDowns(CORNERS, 1e5)}
    args.update(kwargs)
    with pytest.raises(error, match=match):
        PanelStack(args.pop("plates"), args.pop("supports"), args.pop("gaps"), **args)


@pytest.mark.parametrize(("points", "stiffness"), [
    ([], None), ([(0.0, np.nan)], None), ([(0.0, 0.0)], -1.0), ([(0.0, 0.0)], [1e5, 0.0])])
def test_hold_downs_bad_input(points, stiffness):
    with pytest.raises(ValueError, match="HoldDowns"):
        HoldDowns(points, stiffness)


def test_stack_pickles_and_copies_for_another_gap(panel_material):
    import pickle

    mesh = rectangle_mesh(LX, LY, 4, 4)
    plates = [Plate(mesh, panel_material) for _ in range(2)]
    gaps = [GapFE(mesh, h0=5e-3), GapFE(mesh, h0=8e-3)]
    stack = PanelStack(plates, None, gaps, hold_downs=HoldDowns(CORNERS, 1e5))
    again = pickle.loads(pickle.dumps(stack))
    om = 2 * np.pi * 7.0
    assert abs(again.matrix(om) - stack.matrix(om)).max() == 0
    wider = stack.with_gap_parameters(h0=12e-3, gap=1)
    built = PanelStack(plates, None, [gaps[0], GapFE(mesh, h0=12e-3)],
                       hold_downs=HoldDowns(CORNERS, 1e5))
    assert abs(wider.matrix(om) - built.matrix(om)).max() <= 1e-12 * abs(built.matrix(om)).max()
    assert wider.fingerprint == stack.fingerprint
    with pytest.raises(ValueError, match=r"gap must be None or an index in \[0, 1\]"):
        stack.with_gap_parameters(h0=1e-3, gap=2)


def test_stack_in_vacuum_with_a_loss_factor(panel_material):
    """No gaps: the plates on their hold-downs; with a loss factor eta every mode has
    omega = omega_vac sqrt(1 + i eta) (K -> (1 + i eta) K, the mass unchanged)."""
    from skfem_narrowgap import vacuum_modes

    mesh = rectangle_mesh(LX, LY, 6, 6)
    plates = [Plate(mesh, panel_material) for _ in range(2)]
    f_vac = vacuum_modes(plates[0], plates[0].dofs_for({}, CORNERS), 2)[0]
    stack = PanelStack(plates, None, None, hold_downs=HoldDowns(CORNERS), loss_factor=0.04)
    assert repr(stack).startswith("PanelStack(2 plates, in vacuum")
    m = coupled_modes(stack, 4)
    expect = 2 * np.pi * np.repeat(f_vac, 2) * np.sqrt(1 + 0.04j)
    assert np.max(np.abs(m.omega - expect) / np.abs(expect)) < 1e-9
    with pytest.raises(ValueError, match=r"loss_factor must be a number in \[0, 1\)"):
        PanelStack(plates, None, None, loss_factor=-0.1)


@pytest.mark.parametrize(("stiffness", "smaller"), [(None, False), (2e5, False),
                                                    (None, True)])
def test_hold_down_forces_balance_the_stack(stiffness, smaller, panel_material):
    """Newton for the whole stack under base motion: the hold-downs' force on it plus the
    wall's gap pressure on plate 0 equals its mass times acceleration,
    ``sum F + int P_0 dA = -omega^2 sum_i int mu w_i dA`` (absolute w); the interior gaps
    push their two plates equally and oppositely -- also when the outer panel is smaller
    than the inner one (gap 1 then covers the outer panel only, and part of plate 0)."""
    mesh = rectangle_mesh(LX, LY, 6, 6)
    outer = rectangle_mesh(LX, LY / 2, 6, 4, center=(0.0, LY / 2)) if smaller else mesh
    plates = [Plate(mesh, panel_material), Plate(outer, panel_material)]
    plates[1].add_point_mass((0.3, 0.4), 0.5)
    gaps = [GapFE(mesh, h0=5e-3), GapFE(outer, h0=8e-3)]
    points = [(-LX, 0.0), (LX, 0.0), (LX, LY), (-LX, LY)] if smaller else CORNERS
    stack = PanelStack(plates, None, gaps, hold_downs=HoldDowns(points, stiffness),
                       loss_factor=0.02)
    f = np.array([4.0, 9.0, 15.0, 33.0])
    r = stack.harmonic_response(f, BaseMotion(1e-3), hold_down_forces=True, method="direct")
    om2 = (2 * np.pi * f) ** 2
    inertia = -om2 * sum(stack.rigid_modes[i] @ (stack.mass_matrices[i] @ r.displacement[i].T)
                         for i in range(2))
    P0 = stack.split_pressure(r.pressure.T)[0]
    wall = gaps[0].rigid_load_vectors[:, 0] @ P0  # int P_0 dA (heave load of the gap)
    if stiffness is None:
        held = sum(r.hold_down_forces[f"plate {i}"].sum(axis=1) for i in range(2))
    else:
        held = -r.hold_down_forces["base-0"].sum(axis=1)  # tension pulls plate 0 down
        assert list(r.hold_down_forces) == ["base-0", "0-1"]
    assert np.max(np.abs(held + wall - inertia) / np.abs(inertia)) < 1e-9
    d = r.to_dict()
    assert len(d["hold_down_forces_re_n"]) == 2


def test_stack_export_writes_one_file_per_plate_and_gap(tmp_path, panel_material):
    import meshio

    from skfem_narrowgap import write_modes, write_response

    mesh = rectangle_mesh(LX, LY, 4, 4)
    plates = [Plate(mesh, panel_material) for _ in range(2)]
    gaps = [GapFE(mesh, h0=5e-3), GapFE(mesh, h0=8e-3)]
    stack = PanelStack(plates, SUPPORTS, gaps)
    m = coupled_modes(stack, 2)
    files = write_modes(tmp_path / "wing", stack, m)
    assert [f.name for f in files] == ["wing_plate_0.vtu", "wing_plate_1.vtu",
                                       "wing_gap_0.vtu", "wing_gap_1.vtu"]
    gap1 = meshio.read(files[3])
    P1 = stack.split_pressure(m.pressure_shapes)[1]
    vertex = gaps[1].basis.get_dofs(nodes=np.arange(mesh.nvertices)).nodal["u"]
    assert np.allclose(gap1.point_data["mode_0_re"], P1[vertex, 0].real, rtol=1e-12, atol=0)
    r = stack.harmonic_response([5.0, 6.0], OuterPressure(1.0, plate=1))
    out = write_response(tmp_path / "sweep", stack, r)
    assert [f.name for f in out] == ["sweep_plate_0.xdmf", "sweep_plate_1.xdmf",
                                     "sweep_gap_0.xdmf", "sweep_gap_1.xdmf"]


def test_modes_near_a_target_on_a_stack_joined_by_springs(panel_material):
    mesh = rectangle_mesh(LX, LY, 4, 4)
    plates = [Plate(mesh, panel_material) for _ in range(2)]
    stack = PanelStack(plates, None, [GapFE(mesh, h0=5e-3), GapFE(mesh, h0=5e-3)],
                       hold_downs=HoldDowns(CORNERS, 1e5))
    lowest = coupled_modes(stack, 3)
    near = coupled_modes(stack, 1, target_hz=float(lowest.frequency_hz[2]))
    assert abs(near.omega[0] - lowest.omega[2]) < 1e-9 * abs(lowest.omega[2])
    with pytest.raises(ValueError, match="above the highest frequency"):
        coupled_modes(stack, 1, target_hz=1e9)


def test_export_names_of_a_two_plate_stack_and_a_stack_in_vacuum(tmp_path, panel_material):
    """A stack's plates are numbered from the wall outwards (plate 0 the lower one), so its
    files are ``plate_i``, also for two plates and one gap (not the pair's upper/lower), and
    a stack in vacuum writes its plates only."""
    from skfem_narrowgap import write_modes

    mesh = rectangle_mesh(LX, LY, 4, 4)
    plates = [Plate(mesh, panel_material) for _ in range(2)]
    pair = PanelStack(plates, SUPPORTS, [GapFE(mesh, h0=5e-3)], wall=False)
    files = write_modes(tmp_path / "pair", pair, coupled_modes(pair, 1))
    assert [f.name for f in files] == ["pair_plate_0.vtu", "pair_plate_1.vtu", "pair_gap_0.vtu"]
    vacuum = PanelStack(plates, SUPPORTS, None)
    files = write_modes(tmp_path / "vac", vacuum, coupled_modes(vacuum, 1))
    assert [f.name for f in files] == ["vac_plate_0.vtu", "vac_plate_1.vtu"]
