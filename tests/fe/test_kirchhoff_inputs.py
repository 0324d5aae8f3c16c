"""Points on a plate (fe/plates/kirchhoff.py): point masses, springs, point supports and
probes off the plate raise naming the argument, the point and its distance to the mesh; a
point far from every vertex warns (the item is moved there); points as (2, k) arrays or
lists of (x, y).

References independent of kirchhoff.py: the distances are the plane geometry of the square
mesh [-0.5, 0.5]^2 (4 x 4 cells of 0.25 m), the probe values the plate basis's own
``basis.probes`` (scikit-fem) at the same points.
"""

import inspect
import warnings

import numpy as np
import pytest

from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates import kirchhoff as plate_module
from skfem_narrowgap.fe.plates.kirchhoff import Plate

HALF = 0.5  # m: the plate is [-0.5, 0.5]^2 in 4 x 4 cells of 0.25 m


@pytest.fixture
def plate(panel_material):
    """``plate(kind="quad")``: a plate of the paper's material on the square [-0.5, 0.5]^2."""

    def make(kind="quad"):
        return Plate(rectangle_mesh(HALF, HALF, 4, 4, kind=kind), panel_material)

    return make


def _recorded(call):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = call()
    return result, [w for w in caught
                    if issubclass(w.category, plate_module.PointSnapWarning)]


# ---------------------------------------------------------------- off the plate: an error
@pytest.mark.parametrize("kind", ["quad", "tri"])
@pytest.mark.parametrize("method, name", [("add_point_mass", "add_point_mass: xy"),
                                          ("add_spring", "add_spring: xy")])
def test_point_mass_and_spring_off_the_plate_raise(kind, method, name, plate):
    pl = plate(kind)
    # (0.9, 0) is 0.4 m right of the edge x = 0.5; (0.8, 0.9) is 0.5 m from the corner
    for xy, dist in [((0.9, 0.0), "0.4"), ((0.8, 0.9), "0.5")]:
        with pytest.raises(ValueError) as err:
            getattr(pl, method)(xy, 1.0)
        text = str(err.value)
        assert text.startswith(f"{name} = ({xy[0]:g}, {xy[1]:g}) m lies outside the plate mesh, "
                               f"{dist} m from it")
        assert "x in [-0.5, 0.5] m and y in [-0.5, 0.5] m" in text  # the valid range
    assert pl.point_masses == [] and pl.springs == []  # nothing was added


def test_point_support_off_the_plate_raises(plate):
    pl = plate()
    with pytest.raises(ValueError, match=r"^dofs_for: point_supports\[1\] = \(0\.5, 0\.75\) m "
                                         r"lies outside the plate mesh, 0\.25 m from it"):
        pl.dofs_for({}, point_supports=[(0.5, 0.5), (0.5, 0.75)])


def test_points_on_the_boundary_up_to_round_off_are_on_the_plate(plate):
    pl = plate()
    corner = 24  # the vertex at (0.5, 0.5)
    assert np.allclose(pl.mesh.p[:, corner], HALF)
    # 1e-12 m outside: round-off, well within 1e-6 of the 0.25 m cells
    vertex, snaps = _recorded(lambda: pl.add_point_mass((HALF + 1e-12, HALF), 1.0))
    assert vertex == corner and snaps == []
    fixed = pl.dofs_for({}, point_supports=[(HALF, HALF + 1e-12)])
    np.testing.assert_array_equal(fixed, [pl.w_dofs[corner]])
    # but 1e-3 m (4e-3 cells) outside is off the plate
    with pytest.raises(ValueError, match=r"0\.001 m from it"):
        pl.add_spring((HALF + 1e-3, 0.0), 1.0)


# ---------------------------------------------------------------- far from a vertex: a warning
def test_snapping_far_from_a_vertex_warns_at_the_callers_line(plate):
    pl = plate()
    # a cell centre: 0.177 m from its four vertices, more than half the 0.25 m cell
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        line = _line() + 1
        vertex = pl.add_point_mass((0.125, 0.125), 1.0)
        support_line = _line() + 1
        pl.dofs_for({}, point_supports=[(0.0, 0.0), (-0.125, 0.125)])
    snaps = [w for w in caught if issubclass(w.category, plate_module.PointSnapWarning)]
    assert len(snaps) == 2
    assert np.allclose(pl.mesh.p[:, vertex], [0.0, 0.0])
    mass, support = snaps
    assert mass.filename == __file__ and mass.lineno == line
    assert support.filename == __file__ and support.lineno == support_line
    assert str(mass.message).startswith(
        f"add_point_mass: xy = (0.125, 0.125) m is 0.177 m from the nearest mesh vertex "
        f"{vertex} at (0, 0) m, more than 0.5 x the local cell size (0.25 m): the point mass "
        "is applied at that vertex")
    assert str(support.message).startswith("dofs_for: point_supports[1] = (-0.125, 0.125) m")


def _line():
    """The caller's line number."""
    return inspect.currentframe().f_back.f_lineno


def test_snapping_near_a_vertex_is_silent(plate):
    pl = plate()
    # 0.1 m from the vertex (0.25, 0): less than half of the 0.25 m cell
    vertex, snaps = _recorded(lambda: pl.add_spring((0.25, 0.1), 1.0))
    assert snaps == [] and np.allclose(pl.mesh.p[:, vertex], [0.25, 0.0])


# ---------------------------------------------------------------- probes: off the plate
def test_probes_off_the_plate_name_the_point_and_distance(plate):
    pl = plate("tri")
    with pytest.raises(ValueError) as err:
        pl.probes(np.array([[0.1, 0.2, 0.7], [0.1, 0.6, 0.0]]))
    assert str(err.value).startswith(
        "points[1] = (0.2, 0.6) m lies outside the plate mesh, 0.1 m from it")
    assert str(err.value).endswith("1 more of the 3 points are outside too")


@pytest.mark.parametrize("kind", ["quad", "tri"])
def test_probe_on_the_boundary_up_to_round_off(kind, plate):
    pl = plate(kind)
    on = np.array([[HALF, 0.3], [0.2, -HALF]])
    near = on + np.array([[1e-10], [-1e-10]])  # just outside the edges x = 0.5, y = -0.5
    exact = pl.basis.probes(on).toarray()
    np.testing.assert_allclose(pl.probes(near).toarray(), exact, atol=1e-12)


# ---------------------------------------------------------------- probes: two ways to give points
def test_probes_take_a_list_of_pairs_and_the_2_by_k_arrays(plate):
    pl = plate()
    xs, ys = [0.1, -0.3, 0.45], [0.2, 0.05, -0.4]
    reference = pl.basis.probes(np.array([xs, ys])).toarray()
    pairs = list(zip(xs, ys, strict=True))  # [(x0, y0), (x1, y1), (x2, y2)]
    np.testing.assert_array_equal(pl.probes(pairs).toarray(), reference)
    np.testing.assert_array_equal(pl.probes(tuple(pairs)).toarray(), reference)
    np.testing.assert_array_equal(pl.probes(np.array([xs, ys])).toarray(), reference)
    np.testing.assert_array_equal(pl.probes([xs, ys]).toarray(), reference)  # nested lists


def test_probes_asked_again_are_kept_and_unshared(plate, monkeypatch):
    """The same points again (a launch analysis asks at every batch): the kept matrix, equal
    to scikit-fem's probes, without locating the points again; a caller changing its copy
    changes nothing kept; PROBE_SETS_KEPT sets are kept, the oldest dropped first."""
    from skfem_narrowgap.fe.plates import kirchhoff

    located = []
    original = kirchhoff.probe_matrix
    monkeypatch.setattr(kirchhoff, "probe_matrix",
                        lambda *a, **k: located.append(1) or original(*a, **k))
    pl = plate()
    pts = np.array([[0.1, -0.3], [0.2, 0.05]])
    first = pl.probes(pts)
    first.data[:] = 0.0
    again = pl.probes([(0.1, 0.2), (-0.3, 0.05)])  # the same points in the other form
    np.testing.assert_array_equal(again.toarray(), pl.basis.probes(pts).toarray())
    assert len(located) == 1
    for k in range(kirchhoff.PROBE_SETS_KEPT):
        pl.probes(np.array([[0.01 * k], [0.0]]))
    pl.probes(np.array([[0.01 * (kirchhoff.PROBE_SETS_KEPT - 1)], [0.0]]))  # the newest: kept
    assert len(located) == 1 + kirchhoff.PROBE_SETS_KEPT
    np.testing.assert_array_equal(pl.probes(pts).toarray(), pl.basis.probes(pts).toarray())
    assert len(located) == 2 + kirchhoff.PROBE_SETS_KEPT  # the oldest was dropped


def test_a_2_by_2_array_is_two_rows_a_list_of_two_tuples_two_points(plate):
    pl = plate()
    a = np.array([[0.1, 0.2], [0.3, 0.4]])
    rows = pl.basis.probes(a).toarray()  # the points (0.1, 0.3) and (0.2, 0.4)
    np.testing.assert_array_equal(pl.probes(a).toarray(), rows)
    np.testing.assert_array_equal(pl.probes([[0.1, 0.2], [0.3, 0.4]]).toarray(), rows)
    pairs = pl.basis.probes(a.T).toarray()  # the points (0.1, 0.2) and (0.3, 0.4)
    np.testing.assert_array_equal(pl.probes([(0.1, 0.2), (0.3, 0.4)]).toarray(), pairs)
    assert not np.allclose(rows, pairs)


@pytest.mark.parametrize("points, match", [
    ([0.1, 0.2], r"points must have shape \(2, k\).*got shape \(2,\); for one point write "
                 r"\[\(x, y\)\]"),
    (np.zeros((3, 2)), r"got shape \(3, 2\); for k points given as rows \(x, y\) pass the "
                       "transpose"),
    ([(0.1, 0.2, 0.0)], r"points must be a list of points \(x, y\)"),
    ([(0.1, np.nan)], "points must be finite"),
    ([(0.1 + 1j, 0.2)], "points must be real"),
])
def test_probes_bad_points(points, match, plate):
    with pytest.raises(ValueError, match=match):
        plate().probes(points)


# ------------------------------------------------------------------ elements and cells
def test_a_triangle_element_on_quads_says_which_elements_fit_which_cells(panel_material):
    from skfem import ElementQuad1, ElementQuadBFS, ElementTriMorley

    quads = rectangle_mesh(HALF, HALF, 2, 2)
    with pytest.raises(ValueError) as info:
        Plate(quads, panel_material, ElementTriMorley())
    text = str(info.value)
    assert text.startswith("element must fit the mesh's cells: ElementTriMorley is a triangle "
                           "element and the mesh is a MeshQuad1 of quadrilaterals; the plate "
                           "elements are ElementQuadBFS on quadrilaterals")
    assert "ElementTriMorley (the default) or ElementTriArgyris on triangles" in text
    assert "mesh.to_meshtri()" in text and "Mesh.RecombineAll = 0" in text
    with pytest.raises(ValueError, match=r"^element must fit the mesh's cells: ElementQuad1 is "
                                         r"not a plate element"):
        Plate(quads, panel_material, ElementQuad1)
    with pytest.raises(ValueError, match=r"ElementQuadBFS is a quadrilateral element and the "
                                         r"mesh is a MeshTri1 of triangles; .*pass element="
                                         r"None \(ElementTriMorley\), or ElementTriArgyris$"):
        Plate(quads.to_meshtri(), panel_material, ElementQuadBFS)
    # the fix the message names works, boundaries and all
    tri = Plate(quads.to_meshtri(), panel_material, ElementTriMorley())
    assert sorted(tri.mesh.boundaries) == sorted(quads.boundaries)


def test_unstructured_quads_hint_at_triangles_or_a_separate_gap_mesh(panel_material):
    """Quads that are not axis-parallel rectangles (a rotated rectangle mesh: every edge
    oblique) say what to use instead."""
    square = rectangle_mesh(HALF, HALF, 2, 2)
    c, s = np.cos(0.3), np.sin(0.3)
    quads = type(square)(np.array([[c, -s], [s, c]]) @ square.p, square.t)
    with pytest.raises(ValueError) as info:
        Plate(quads, panel_material)
    text = str(info.value)
    assert text.startswith(f"ElementQuadBFS needs a mesh of axis-parallel rectangles, but "
                           f"{quads.nfacets} of the mesh's {quads.nfacets} edges are oblique "
                           "(the first at (")
    assert "Plate(mesh.to_meshtri(), material)" in text and "ElementTriArgyris" in text
    assert "GapFE takes its own mesh, which may differ from the plate's" in text
    Plate(quads.to_meshtri(), panel_material)  # the fix named works
