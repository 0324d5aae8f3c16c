"""VTU / XDMF export (export.py): write to tmp_path, read back with meshio, compare.

References independent of export.py: the mesh itself (points, connectivity), the fields
evaluated here by point probes of the finite element bases at the vertices (not by the DOF
naming export.py uses), and numpy's real/imag/abs/angle of the values written.
"""

from functools import cache
from types import SimpleNamespace

import meshio
import numpy as np
import pytest
from meshio.xdmf import TimeSeriesReader
from skfem import ElementTriP2, MeshTri2

from skfem_narrowgap.coupled.loads import PointForce
from skfem_narrowgap.coupled.modes import coupled_modes
from skfem_narrowgap.coupled.panel import CoupledPanel
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.io.export import (
    complex_point_data,
    vertex_values,
    write_fields,
    write_modes,
    write_plate,
    write_pressure,
    write_response,
    write_series,
)
from skfem_narrowgap.paper.data import FLEXIBLE_PANEL

LX, LY = FLEXIBLE_PANEL["lx"], FLEXIBLE_PANEL["ly"]


def read_series(path):
    """(points, cells, [(time, point_data), ...]) of an XDMF time series."""
    reader = TimeSeriesReader(path)
    points, cells = reader.read_points_cells()
    steps = []
    for k in range(reader.num_steps):
        t, pd, _ = reader.read_data(k)
        steps.append((t, pd))
    return points, cells, steps


def check_mesh(points, cells, mesh, kind):
    np.testing.assert_array_equal(points[:, :2], mesh.p.T)
    np.testing.assert_array_equal(points[:, 2], 0.0)
    assert len(cells) == 1 and cells[0].type == kind
    np.testing.assert_array_equal(cells[0].data, mesh.t.T)


def check_complex(pd, name, z, vector=False, tol=0.0):
    """The four real arrays of a complex field, from numpy directly; ``tol`` (relative to
    max |z|) when z comes from probes rather than from the values written (then the phase
    only where |z| is not round-off, at the supports)."""
    atol = tol * np.abs(z).max()
    np.testing.assert_allclose(pd[f"{name}_re"], z.real, rtol=0, atol=atol)
    np.testing.assert_allclose(pd[f"{name}_im"], z.imag, rtol=0, atol=atol)
    np.testing.assert_allclose(pd[f"{name}_abs"], np.abs(z), rtol=1e-15, atol=atol)
    big = np.abs(z) > (1e-6 if tol else 0.0) * np.abs(z).max()
    # compared modulo 360 degrees: a real value with a round-off imaginary part has the
    # phase +180 or -180 (both right)
    dphase = pd[f"{name}_phase_deg"][big] - np.degrees(np.angle(z[big]))
    dphase = (dphase + 180.0) % 360.0 - 180.0
    np.testing.assert_allclose(dphase, 0.0, rtol=0,
                               atol=1e-12 + 1e3 * tol + 1e-14 * 180.0)
    if vector:
        v = pd[f"{name}_re_vector"]
        np.testing.assert_array_equal(v[:, :2], 0.0)
        np.testing.assert_allclose(v[:, 2], z.real, rtol=0, atol=atol)
    else:
        assert f"{name}_re_vector" not in pd


@pytest.mark.parametrize("kind", ["quad", "tri"])
def test_vtu_round_trip(tmp_path, kind):
    mesh = rectangle_mesh(0.5, 0.3, 4, 3, kind=kind)
    x, y = mesh.p
    z = (x + 0.1) * np.exp(1j * 3 * y) - 0.2j
    real = x**2 - y
    path = write_fields(tmp_path / "f.vtu", mesh, {"z": z, "r": real}, vector=True)
    m = meshio.read(path)
    check_mesh(m.points, m.cells, mesh, "quad" if kind == "quad" else "triangle")
    check_complex(m.point_data, "z", z, vector=True)
    np.testing.assert_array_equal(m.point_data["r"], real)
    assert "r_re" not in m.point_data


def test_xdmf_single_and_series_round_trip(tmp_path):
    mesh = rectangle_mesh(0.5, 0.3, 3, 2, kind="tri")
    x, y = mesh.p
    z = x - 1j * y
    _, cells, steps = read_series(write_fields(tmp_path / "one.xdmf", mesh, {"z": z}))
    assert len(steps) == 1 and steps[0][0] == 0.0
    check_complex(steps[0][1], "z", z)
    series = [(5.0, {"z": z}), (7.5, {"z": 2j * z})]
    points, cells, steps = read_series(write_series(tmp_path / "s.xdmf", mesh, series,
                                                    vector=True))
    check_mesh(points, cells, mesh, "triangle")
    assert [t for t, _ in steps] == [5.0, 7.5]
    check_complex(steps[0][1], "z", z, vector=True)
    check_complex(steps[1][1], "z", 2j * z, vector=True)


def test_vertex_values_are_the_fields_at_the_vertices(panel_material):
    """Against point probes of the bases at the vertices: BFS plate (w, not the slopes),
    a P2 pressure (its midside DOFs are not written)."""
    mesh = rectangle_mesh(LX, LY, 4, 4)
    plate = Plate(mesh, panel_material)
    rng = np.random.default_rng(0)
    U = rng.standard_normal((plate.ndofs, 2)) + 1j * rng.standard_normal((plate.ndofs, 2))
    np.testing.assert_allclose(vertex_values(plate.basis, U), plate.probes(mesh.p) @ U,
                               rtol=1e-12, atol=1e-12)
    tri = rectangle_mesh(0.5, 0.3, 3, 3, kind="tri")
    gap = GapFE(tri, ElementTriP2(), h0=2e-3)
    Pd = rng.standard_normal(gap.basis.N)
    probe = gap.basis.probes(tri.p)
    np.testing.assert_allclose(vertex_values(gap.basis, Pd), probe @ Pd, rtol=1e-12,
                               atol=1e-12)


def test_write_plate_and_pressure(tmp_path, paper_panel):
    system = paper_panel(10e-3, 4)
    plate, gap = system.plates[0], system.gap
    r = system.harmonic_response([12.0], PointForce((0.2, 0.1)))
    U, Pk = r.displacement[0][0], r.pressure[0]
    m = meshio.read(write_plate(tmp_path / "w.vtu", plate, U))
    check_complex(m.point_data, "w", plate.probes(plate.mesh.p) @ U, vector=True, tol=1e-12)
    m = meshio.read(write_plate(tmp_path / "w2.vtu", plate, {"a": U, "b": 2 * U}))
    np.testing.assert_allclose(m.point_data["b_im"], 2 * m.point_data["a_im"])
    _, _, steps = read_series(write_pressure(tmp_path / "p.xdmf", gap, Pk))
    check_complex(steps[0][1], "p", gap.basis.probes(gap.mesh.p) @ Pk, tol=1e-12)


def test_write_modes_vtu_and_xdmf(tmp_path, paper_panel):
    system = paper_panel(10e-3, 4)
    modes = coupled_modes(system, 2)
    plate, gap = system.plates[0], system.gap
    w = plate.probes(plate.mesh.p) @ modes.plate_shapes[0]
    p = gap.basis.probes(gap.mesh.p) @ modes.pressure_shapes
    paths = write_modes(tmp_path / "m", system, modes)
    assert [q.name for q in paths] == ["m_plate.vtu", "m_gap.vtu"]
    mp, mg = meshio.read(paths[0]), meshio.read(paths[1])
    for j in range(2):
        check_complex(mp.point_data, f"mode_{j}", w[:, j], vector=True, tol=1e-12)
        check_complex(mg.point_data, f"mode_{j}", p[:, j], tol=1e-12)
    # the modes are numbered as print(modes) numbers them (its first column)
    printed = [int(line.split()[0]) for line in repr(modes).splitlines()[2:]]
    assert printed == [0, 1]
    assert sorted(k for k in mp.point_data if k.endswith("_re")) == [f"mode_{j}_re"
                                                                      for j in printed]
    # each file says each mode's frequency, damping and added mass (VTK field data)
    for m in (mp, mg):
        assert sorted(m.field_data) == ["added_mass_kg", "damped_frequency_hz",
                                        "damping_ratio", "frequency_hz",
                                        "vacuum_frequency_hz"]
        np.testing.assert_allclose(m.field_data["frequency_hz"], np.abs(modes.omega) / 2 / np.pi,
                                   rtol=1e-15)
        np.testing.assert_allclose(m.field_data["damping_ratio"],
                                   modes.omega.imag / np.abs(modes.omega), rtol=1e-15)
        np.testing.assert_allclose(m.field_data["added_mass_kg"], modes.added_mass, rtol=1e-15)
        np.testing.assert_allclose(m.field_data["damped_frequency_hz"],
                                   modes.omega.real / 2 / np.pi, rtol=1e-15)
        np.testing.assert_allclose(m.field_data["vacuum_frequency_hz"],
                                   modes.vacuum_frequency_hz, rtol=1e-15)
    paths = write_modes(tmp_path / "m", system, modes, fmt="xdmf")
    _, _, steps = read_series(paths[0])
    np.testing.assert_allclose([t for t, _ in steps], modes.frequency_hz, rtol=1e-12)
    for j, (_, pd) in enumerate(steps):
        check_complex(pd, "mode", w[:, j], vector=True, tol=1e-12)
    _, _, steps = read_series(paths[1])
    check_complex(steps[1][1], "mode", p[:, 1], tol=1e-12)


def test_write_modes_of_a_stack_and_response(tmp_path, panel_material, panel_supports):
    mesh = rectangle_mesh(LX, LY, 4, 4)
    stack = CoupledPanel(Plate(mesh, panel_material), panel_supports, GapFE(mesh, h0=5e-3),
                         lower=Plate(mesh, panel_material), lower_bcs=panel_supports)
    paths = write_modes(tmp_path / "s", stack, coupled_modes(stack, 1))
    assert [q.name for q in paths] == ["s_upper.vtu", "s_lower.vtu", "s_gap.vtu"]
    f = np.array([5.0, 9.0, 14.0])
    r = stack.harmonic_response(f, PointForce((0.1, 0.1), plate=1))
    paths = write_response(tmp_path / "r", stack, r, indices=[0, 2])
    assert [q.name for q in paths] == ["r_upper.xdmf", "r_lower.xdmf", "r_gap.xdmf"]
    for i, q in enumerate(paths[:2]):
        _, _, steps = read_series(q)
        assert [t for t, _ in steps] == [5.0, 14.0]
        w = stack.plates[i].probes(mesh.p) @ r.displacement[i].T
        check_complex(steps[1][1], "w", w[:, 2], vector=True, tol=1e-12)
    _, _, steps = read_series(paths[2])
    check_complex(steps[0][1], "p", stack.gap.basis.probes(mesh.p) @ r.pressure[0], tol=1e-12)


@pytest.fixture(scope="module")
def bad(paper_panel):
    """What the bad calls are given, each built when first asked: the paper's panel on 2 x 2
    elements (``bad.system()``), its first mode (``bad.modes()``) and a response
    (``bad.response(fields)``)."""

    @cache
    def system():
        return paper_panel(10e-3, 2)

    @cache
    def modes():
        return coupled_modes(system(), 1)

    @cache
    def response(fields):
        return system().harmonic_response([5.0, 6.0], PointForce((0.0, 0.0)), fields=fields)

    return SimpleNamespace(system=system, modes=modes, response=response)


def small_mesh():
    return rectangle_mesh(0.5, 0.3, 2, 2)  # 3 x 3 = 9 vertices


def zeros(n=9):
    return np.zeros(n, dtype=complex)


def p2_gap():
    """P2 on 3 x 3 squares split in two: (2 * 3 + 1)^2 = 49 nodes, one DOF each."""
    return GapFE(rectangle_mesh(0.5, 0.3, 3, 3, kind="tri"), ElementTriP2(), h0=2e-3)


BAD_INPUT = [
    pytest.param(lambda d, bad: write_fields(d / "f.vtk", small_mesh(), {"z": zeros()}),
                 ValueError, r"path must end in one of \['\.vtu', '\.xdmf'\], got '.*f\.vtk'",
                 id="write_fields-suffix"),
    pytest.param(lambda d, bad: write_series(d / "f.vtu", small_mesh(), [(0.0, {"z": zeros()})]),
                 ValueError, r"path must end in one of \['\.xdmf'\], got '.*f\.vtu'",
                 id="write_series-suffix"),
    pytest.param(lambda d, bad: write_series(d / "f.xdmf", small_mesh(), []),
                 ValueError, r"steps must hold at least one \(time, fields\) pair",
                 id="write_series-no-steps"),
    pytest.param(lambda d, bad: write_fields(d / "f.vtu", small_mesh(), {"z": zeros(8)}),
                 ValueError, r"field 'z' must have one value per vertex \(9\), got shape \(8,\)",
                 id="write_fields-field-length"),
    pytest.param(lambda d, bad: write_fields(d / "f.vtu", MeshTri2.init_symmetric(),
                                             {"z": zeros()}),
                 ValueError, r"mesh must be a MeshTri1 or MeshQuad1, got MeshTri2",
                 id="write_fields-quadratic-mesh"),
    pytest.param(lambda d, bad: complex_point_data("", zeros()),
                 ValueError, r"field names must be non-empty strings, got ''",
                 id="complex_point_data-empty-name"),
    pytest.param(lambda d, bad: vertex_values(p2_gap().basis, np.zeros(48)),
                 ValueError, r"dofs must have 49 rows \(the basis DOFs\), got \(48,\)",
                 id="vertex_values-dof-count"),
    pytest.param(lambda d, bad: write_plate(d / "w.vtu", bad.system().gap, zeros()),
                 TypeError, r"plate must be a Plate or another structure, got GapFE",
                 id="write_plate-not-a-plate"),
    pytest.param(lambda d, bad: write_pressure(d / "p.vtu", bad.system().plates[0], zeros()),
                 TypeError, r"gap must be a GapFE, got Plate", id="write_pressure-not-a-gap"),
    pytest.param(lambda d, bad: write_modes(d / "m", bad.system(), None),
                 TypeError, r"modes must be CoupledModes, got NoneType", id="write_modes-none"),
    pytest.param(lambda d, bad: write_modes(d / "m", bad.system(), bad.modes(), fmt="vtk"),
                 ValueError, r"fmt must be 'vtu' or 'xdmf', got 'vtk'", id="write_modes-fmt"),
    pytest.param(lambda d, bad: write_response(d / "r", bad.system(), bad.modes()),
                 TypeError, r"response must be a HarmonicResponse, got CoupledModes",
                 id="write_response-modes-given"),
    pytest.param(lambda d, bad: write_response(d / "r", bad.system(), bad.response(False)),
                 ValueError,
                 r"the response has no fields: run harmonic_response\(\.\.\., fields=True\)",
                 id="write_response-no-fields"),
    pytest.param(lambda d, bad: write_response(d / "r", bad.system(), bad.response(True),
                                               indices=[2]),
                 ValueError, r"indices must lie in \[0, 1\], got \[2\]",
                 id="write_response-index-out-of-range"),
]


@pytest.mark.parametrize(("call", "error", "match"), BAD_INPUT)
def test_bad_input_raises_a_clear_error(tmp_path, bad, call, error, match):
    with pytest.raises(error, match=match):
        call(tmp_path, bad)
