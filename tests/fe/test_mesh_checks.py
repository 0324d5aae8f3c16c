"""Meshes that would give a wrong answer: merged, rejected or warned about.

Every mesh here is built by hand, with a known area, boundary length or number of nodes; the
force on a cracked panel is compared with the analytical series solution.
"""

import importlib.util
import warnings
from pathlib import Path

import meshio
import numpy as np
import pytest
import skfem
from meshio.xdmf import TimeSeriesWriter
from skfem.io.meshio import to_meshio

from skfem_narrowgap.fe.meshes.checks import MeshWarning, check_mesh_scales
from skfem_narrowgap.fe.meshes.errors import MeshFormatError
from skfem_narrowgap.fe.meshes.parts import boundary_length, mesh_area
from skfem_narrowgap.fe.meshes.read import from_meshio, load_mesh
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh

LIBRARY = Path(__file__).resolve().parents[2] / "meshes"
SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
TWO_TRIANGLES = [[0, 1, 2], [0, 2, 3]]


def _quiet(fn, *args, **kwargs):
    """Call ``fn`` and fail on any warning."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return fn(*args, **kwargs)


def _cracked(lx=0.49, ly=0.35, nx=8, ny=6):
    """A triangle mesh of the rectangle whose cells right of x = 0 have their own copies of
    the ny + 1 nodes on x = 0: an internal crack along x = 0."""
    mesh = rectangle_mesh(lx, ly, nx, ny, kind="tri")
    p, t = mesh.p.T.copy(), mesh.t.T.copy()
    on_line = np.flatnonzero(np.abs(p[:, 0]) < 1e-12)
    copy = {int(k): len(p) + i for i, k in enumerate(on_line)}
    p = np.vstack([p, p[on_line]])
    right = p[t].mean(axis=1)[:, 0] > 0
    t[right] = np.vectorize(lambda k: copy.get(int(k), int(k)))(t[right])
    return meshio.Mesh(p, [("triangle", t)]), len(on_line)


# --------------------------------------------------------------------- coincident nodes


def test_crack_of_unmerged_nodes_is_merged_with_a_warning():
    m, n_line = _cracked()
    assert n_line == 7 and len(m.points) == 9 * 7 + 7
    with pytest.warns(UserWarning, match=r"meshio.Mesh: merged 7 coincident nodes") as rec:
        mesh = from_meshio(m)
    assert issubclass(rec[0].category, MeshWarning)
    assert mesh.nvertices == 9 * 7
    # connected again: the boundary is the rectangle's perimeter only, 2 (nx + ny) facets
    assert len(mesh.boundary_facets()) == 2 * (8 + 6)
    perimeter = mesh.with_boundaries({"perimeter": mesh.boundary_facets()})
    assert boundary_length(perimeter, "perimeter") == pytest.approx(2 * (0.98 + 0.70), rel=1e-12)
    assert mesh_area(mesh) == pytest.approx(0.98 * 0.70, rel=1e-12)


def test_disconnected_triangles_from_a_file_give_the_series_force(tmp_path):
    """Every triangle with its own three nodes (as some exporters write them)."""
    from skfem_narrowgap.fe.gap.gap_fe import GapFE
    from skfem_narrowgap.physics.gas import PAPER_AIR
    from skfem_narrowgap.reference.analytical import translating_panel_force

    lx, ly, h0, omega = 0.49, 0.35, 2e-3, 2 * np.pi * 5.0
    ref = rectangle_mesh(lx, ly, 8, 6, kind="tri")
    t = ref.t.T
    points = np.column_stack([ref.p.T[t.ravel()], np.zeros(t.size)])
    path = tmp_path / "soup.vtu"
    meshio.write(path, meshio.Mesh(points, [("triangle", np.arange(t.size).reshape(-1, 3))]))
    n_merged = t.size - ref.nvertices
    with pytest.warns(UserWarning, match=rf"soup.vtu: merged {n_merged} coincident nodes"):
        mesh = load_mesh(path)
    assert mesh.nvertices == ref.nvertices and mesh.nelements == ref.nelements
    mesh = mesh.with_boundaries({"perimeter": mesh.boundary_facets()})
    force = GapFE(mesh, skfem.ElementTriP2(), h0=h0, open="perimeter").force(omega, 1.0)
    exact = translating_panel_force(omega, h0, lx, ly, PAPER_AIR)
    assert abs(force / exact - 1) < 5e-3


def test_graded_mesh_keeps_its_close_nodes():
    # a corner cell of 1e-7 m x 1e-6 m next to 1 m wide ones: no merge, and its area of
    # 5e-14 m^2, tiny against the mesh (1 m^2) but not against its own edges, is no zero area
    mesh = skfem.MeshTri1.init_tensor(np.array([0.0, 1e-7, 1.0]), np.array([0.0, 1e-6, 1.0]))
    out = _quiet(from_meshio, to_meshio(mesh))
    assert out.nvertices == 9
    assert mesh_area(out) == pytest.approx(1.0, rel=1e-12)


# --------------------------------------------------------------------- duplicates, overlaps


@pytest.mark.parametrize("cells, tags, match", [
    ([[0, 1, 2], [0, 2, 3], [0, 1, 2]], None, "1 duplicate triangle cells: the same nodes"),
    ([[0, 1, 2], [0, 2, 3], [1, 2, 0]], None, "same corner nodes in another order"),
    ([[0, 1, 2], [0, 2, 3], [0, 1, 2]], [1, 1, 1], "in the same physical group"),
])
def test_duplicate_cells_are_rejected(cells, tags, match):
    cell_data = {} if tags is None else {"gmsh:physical": [tags]}
    with pytest.raises(MeshFormatError, match=match):
        from_meshio(meshio.Mesh(SQUARE, [("triangle", cells)], cell_data=cell_data))


def test_gmsh22_repeats_in_different_groups_are_still_merged():
    m = meshio.Mesh(SQUARE, [("triangle", TWO_TRIANGLES), ("triangle", [[0, 1, 2]])],
                    cell_data={"gmsh:physical": [[1, 1], [2]]},
                    field_data={"gap": [1, 2], "half": [2, 2]})
    assert _quiet(from_meshio, m).nelements == 2


def test_copy_of_the_mesh_on_its_own_nodes_is_a_duplicate():
    # the same two triangles twice, on separate copies of the nodes: merged, then duplicates
    p = np.vstack([SQUARE, SQUARE])
    m = meshio.Mesh(p, [("triangle", [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])])
    with pytest.warns(UserWarning, match="merged 4 coincident nodes"), pytest.raises(
            MeshFormatError, match=r"2 duplicate .* \(after merging 4 coincident nodes\)"):
        from_meshio(m)


def test_folded_cell_is_rejected():
    # both triangles lie above their common edge (0,0)-(1,0): total area 0.75, covered 0.5
    p = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 1.0], [0.5, 0.5]])
    with pytest.raises(MeshFormatError, match="same side of their common edge"):
        from_meshio(meshio.Mesh(p, [("triangle", [[0, 1, 2], [0, 1, 3]])]))


def test_edge_of_three_cells_is_rejected():
    p = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 1.0], [0.5, -1.0], [0.5, 2.0]])
    with pytest.raises(MeshFormatError, match="shared by more than two triangle cells"):
        from_meshio(meshio.Mesh(p, [("triangle", [[0, 1, 2], [1, 0, 3], [0, 1, 4]])]))


def test_overlapping_parts_are_rejected():
    # a second square shifted by (0.5, 0.5) on its own nodes: the boundaries cross
    p = np.vstack([SQUARE, SQUARE + 0.5])
    m = meshio.Mesh(p, [("triangle", [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])])
    with pytest.raises(MeshFormatError, match="boundary edges cross or touch"):
        from_meshio(m)


def test_part_lying_inside_another_is_rejected():
    p = np.vstack([3 * SQUARE, SQUARE + 1])  # the unit square inside the 3 m square
    m = meshio.Mesh(p, [("triangle", [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])])
    with pytest.raises(MeshFormatError, match="overlapping parts: the mesh has 2 parts"):
        from_meshio(m)


def test_hanging_node_is_rejected():
    # node 4 = (0.5, 0.5) lies on the hypotenuse of cell 0 but is none of its nodes
    p = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [0.5, 0.5]])
    m = meshio.Mesh(p, [("triangle", [[0, 1, 2], [1, 3, 4], [3, 2, 4]])])
    with pytest.raises(MeshFormatError, match="non-conforming mesh"):
        from_meshio(m)


def test_non_convex_quad_is_rejected():
    p = np.array([[0.0, 0.0], [2.0, 0.0], [0.5, 0.5], [0.0, 2.0]])
    with pytest.raises(MeshFormatError, match="1 of 1 quad cells are not convex"):
        from_meshio(meshio.Mesh(p, [("quad", [[0, 1, 2, 3]])]))


def test_disconnected_parts_warn_with_their_number():
    p = np.vstack([SQUARE, SQUARE + [5.0, 0.0], SQUARE + [0.0, 5.0]])
    cells = [[4 * k + i for i in c] for k in range(3) for c in TWO_TRIANGLES]
    with pytest.warns(UserWarning, match="the mesh has 3 disconnected parts"):
        mesh = from_meshio(meshio.Mesh(p, [("triangle", cells)]))
    assert mesh_area(mesh) == pytest.approx(3.0, rel=1e-12)


# --------------------------------------------------------------------- scale, offset


def test_mesh_far_from_the_origin_has_no_false_zero_areas():
    lx, ly = 0.49, 0.35
    mesh = rectangle_mesh(lx, ly, 8, 6, kind="tri", center=(1e8, -1e8))
    out = _quiet(from_meshio, to_meshio(mesh))
    assert out.nelements == 96
    # 1e8 m carries 1.5e-8 m of round-off per coordinate: the area to ~1e-7
    assert mesh_area(out) == pytest.approx(4 * lx * ly, rel=1e-6)


def test_mesh_in_mm_warns():
    m = to_meshio(rectangle_mesh(490.0, 490.0, 4, 4))  # the translating panel in mm
    with pytest.warns(UserWarning, match=r"980 m x 980 m .* is the mesh in mm\?"):
        mesh = from_meshio(m)
    assert mesh_area(mesh) == pytest.approx(960400.0, rel=1e-12)
    _quiet(from_meshio, to_meshio(rectangle_mesh(0.49, 0.49, 4, 4)))


def test_check_mesh_scales():
    plate = rectangle_mesh(0.49, 0.49, 4, 4)
    with pytest.warns(UserWarning, match=r"differ in size by a factor 1e\+03"):
        assert check_mesh_scales(plate, rectangle_mesh(490.0, 490.0, 4, 4)) == pytest.approx(
            1000.0, rel=1e-12)
    assert _quiet(check_mesh_scales, plate, rectangle_mesh(0.49, 0.49, 2, 3)) == 1.0
    assert _quiet(check_mesh_scales, plate, rectangle_mesh(0.245, 0.245, 2, 2)) == 2.0
    with pytest.raises(TypeError, match="gap_mesh must be a skfem.Mesh"):
        check_mesh_scales(plate, None)


# --------------------------------------------------------------------- unreadable files


def _library_half(path):
    text = (LIBRARY / "translating_panel_tri.msh").read_text()
    path.write_text(text[: len(text) // 2])


def _vtu_as_msh(path):
    meshio.write(path.with_suffix(".vtu"), to_meshio(rectangle_mesh(1.0, 1.0, 1, 1)))
    path.write_bytes(path.with_suffix(".vtu").read_bytes())


@pytest.mark.parametrize("name, fill, fmt", [
    ("empty.msh", lambda p: p.write_text(""), "gmsh"),
    ("garbage.msh", lambda p: p.write_text("hello\n"), "gmsh"),
    ("truncated.msh", _library_half, "gmsh"),
    ("wrong.msh", _vtu_as_msh, "gmsh"),
    ("garbage.vtk", lambda p: p.write_text("garbage"), "vtk"),
    ("empty.vtu", lambda p: p.write_text(""), "vtu"),
    ("garbage.vtu", lambda p: p.write_text("<xml"), "vtu"),
    ("garbage.xdmf", lambda p: p.write_text("garbage"), "xdmf"),
])
def test_unreadable_files_raise_mesh_format_error(tmp_path, name, fill, fmt):
    path = tmp_path / name
    fill(path)
    with pytest.raises(MeshFormatError) as info:  # not SystemExit, not a bare ValueError
        load_mesh(path)
    message = str(info.value)
    assert f"meshio cannot read {path} as {fmt}" in message, message


def test_this_packages_own_xdmf_series_is_read(tmp_path):
    # as skfem_narrowgap.io.export writes it: meshio's TimeSeriesWriter with XML data
    mesh = rectangle_mesh(0.49, 0.3, 4, 3, kind="tri")
    m = to_meshio(mesh)
    path = tmp_path / "pressure.xdmf"
    with TimeSeriesWriter(path, data_format="XML") as writer:
        writer.write_points_cells(np.column_stack([m.points, np.zeros(len(m.points))]),
                                  [("triangle", mesh.t.T)])
        writer.write_data(1.0, point_data={"p_re": np.zeros(mesh.nvertices)})
    out = _quiet(load_mesh, path)
    np.testing.assert_array_equal(out.t, mesh.t)
    np.testing.assert_allclose(out.p, mesh.p, rtol=0, atol=1e-15)


PLAIN_XDMF = """<?xml version="1.0"?>
<Xdmf Version="3.0"><Domain><Grid Name="mesh" GridType="Uniform">
<Topology TopologyType="Triangle" NumberOfElements="2">
<DataItem Dimensions="2 3" DataType="Int" Format="XML">0 1 2 0 2 3</DataItem></Topology>
<Geometry GeometryType="XY">
<DataItem Dimensions="4 2" DataType="Float" Precision="8" Format="XML">0 0 1 0 1 1 0 1</DataItem>
</Geometry></Grid></Domain></Xdmf>
"""


def test_plain_xdmf_needs_h5py(tmp_path):
    path = tmp_path / "plain.xdmf"
    path.write_text(PLAIN_XDMF)
    if importlib.util.find_spec("h5py") is not None:
        assert mesh_area(load_mesh(path)) == pytest.approx(1.0, rel=1e-12)
        return
    with pytest.raises(MeshFormatError, match=r"plain.xdmf as xdmf: .*pip install h5py") as info:
        load_mesh(path)
    assert isinstance(info.value.__cause__, ImportError)
