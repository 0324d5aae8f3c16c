"""Plane-wave sums over a face's quadrature points (launch/plane_wave_sums.py) against the
sums formed wave by wave with one exponential per point."""

from __future__ import annotations

import numpy as np
import pytest
from skfem import MeshQuad1

from skfem_narrowgap import Plate, rectangle_mesh
from skfem_narrowgap.launch.acoustic_loads import diffuse_directions
from skfem_narrowgap.launch.plane_wave_sums import CellOffsets, plane_wave_sums
from skfem_narrowgap.paper.flexible_panel import panel_material


def _wave_by_wave(x, W, kappa):
    return np.array([W.T @ np.exp(-1j * (x.T @ kappa[:, j])) for j in range(kappa.shape[1])]).T


def _face(mesh):
    return Plate(mesh, panel_material()).face


@pytest.fixture(scope="module")
def waves():
    s, _ = diffuse_directions(40.0)
    return 19.0 * s  # up to 19 rad/m on a 1.7 m face: kr up to 32


def test_equal_cells_take_the_shared_offsets(waves):
    """A structured rectangle: one group of cells, (cells + q) exponentials a wave, the
    same sums as wave by wave."""
    face = _face(rectangle_mesh(0.8375, 0.625, 6, 5))
    cells = CellOffsets(face.cell_points)
    assert len(cells.groups) == 1 and cells.worthwhile
    assert cells.grid is not None and cells.grid[0].size == 6 and cells.grid[1].size == 5
    rng = np.random.default_rng(4)
    W = rng.standard_normal((face.points.shape[1], 3)) + 1j * rng.standard_normal(
        (face.points.shape[1], 3))
    ref = _wave_by_wave(face.points, W, waves)
    got = plane_wave_sums(face.points, W, waves, cells)
    assert np.abs(got - ref).max() <= 1e-12 * np.abs(W).sum(axis=0).max()


def test_a_graded_mesh_groups_its_cells_by_size(waves):
    """Cells of three widths: three groups, the same sums; a perturbed mesh of all
    different cells takes the plain sums."""
    x = np.array([-0.8, -0.5, -0.2, 0.1, 0.3, 0.5, 0.8])  # widths 0.3, 0.2 and 0.3
    y = np.array([-0.6, -0.3, 0.0, 0.3, 0.6])
    mesh = MeshQuad1.init_tensor(x, y)
    face = _face(mesh)
    cells = CellOffsets(face.cell_points)
    assert len(cells.groups) == 2 and cells.worthwhile  # widths 0.3 and 0.2
    rng = np.random.default_rng(5)
    W = rng.standard_normal((face.points.shape[1], 2)) + 0j
    ref = _wave_by_wave(face.points, W, waves)
    assert np.abs(plane_wave_sums(face.points, W, waves, cells) - ref).max() <= \
        1e-12 * np.abs(W).sum(axis=0).max()
    p = mesh.p.copy()
    inner = (np.abs(p[0]) < 0.79) & (np.abs(p[1]) < 0.59)
    p[:, inner] += rng.uniform(-0.02, 0.02, (2, inner.sum()))
    bent = CellOffsets(_face(MeshQuad1(p, mesh.t).to_meshtri()).cell_points)  # Morley
    assert not bent.worthwhile


def test_equal_cells_off_a_tensor_grid_take_the_exponentials_of_each_origin(waves):
    """An L-shaped face of equal squares: one group of cells, but its origins are not a
    tensor grid (a quadrant is missing), so each origin has its own exponential: the same
    sums as wave by wave."""
    full = MeshQuad1.init_tensor(np.linspace(-0.8, 0.8, 9), np.linspace(-0.6, 0.6, 7))
    centre = full.p[:, full.t].mean(axis=1)
    keep = ~((centre[0] > 0) & (centre[1] > 0))
    mesh = MeshQuad1(full.p, full.t[:, keep]).remove_unused_nodes()
    face = _face(mesh)
    cells = CellOffsets(face.cell_points)
    assert len(cells.groups) == 1 and cells.grid is None
    rng = np.random.default_rng(6)
    W = rng.standard_normal((face.points.shape[1], 2)) + 1j
    ref = _wave_by_wave(face.points, W, waves)
    assert np.abs(plane_wave_sums(face.points, W, waves, cells) - ref).max() <= \
        1e-12 * np.abs(W).sum(axis=0).max()


def test_cell_points_are_the_face_points_cell_by_cell():
    face = _face(rectangle_mesh(0.5, 0.4, 3, 2))
    assert face.cell_points.shape[0] == 2 and face.cell_points.ndim == 3
    np.testing.assert_array_equal(face.cell_points.reshape(2, -1), face.points)


def test_cell_offsets_refuse_a_flat_array():
    with pytest.raises(ValueError, match=r"x must have shape \(2, cells, q\)"):
        CellOffsets(np.zeros((2, 10)))
