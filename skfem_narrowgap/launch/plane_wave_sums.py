r"""Sums of plane waves over a face's quadrature points, for many wave vectors at once.

The sums :math:`\sum_q W_{qk}\, e^{-i\boldsymbol\kappa_j\cdot\mathbf x_q}` are the load of
every plane wave of a diffuse field on every output's adjoint field
(:mod:`~skfem_narrowgap.launch.acoustic_loads`).

Wave vectors :math:`\boldsymbol\kappa` in rad/m, points in m; the sign of the phase is that of
a pressure :math:`e^{i(\omega t - \boldsymbol\kappa\cdot\mathbf x)}`, time ``exp(i omega t)``.
Two savings, both exact:

* **Opposite directions.** When the second half of the wave vectors are the opposites of the
  first (:func:`~skfem_narrowgap.launch.acoustic_loads.diffuse_directions` gives them so),
  :math:`\sum W e^{+i\kappa\cdot x} = \overline{\sum \overline W e^{-i\kappa\cdot x}}`: half
  the exponentials.
* **Cells that are translates.** On a mesh of equal cells (a structured rectangle: every cell
  of :func:`~skfem_narrowgap.fe.meshes.rectangle.rectangle_mesh`), the quadrature points of
  cell c are :math:`\mathbf x_{cq} = \mathbf o_c + \boldsymbol\delta_q` with the same offsets
  for every cell, so that :math:`e^{-i\kappa\cdot x_{cq}} = e^{-i\kappa\cdot o_c}
  e^{-i\kappa\cdot\delta_q}`: (cells + points per cell) exponentials per wave instead of
  cells x points per cell (the stowed wing's 12 x 12 face: 160 instead of 2 304), the
  products and sums on top. Where the cells' origins are the nodes of a tensor grid
  :math:`(x_i, y_j)`, :math:`e^{-i\kappa\cdot o_c} = e^{-i\kappa_x x_i} e^{-i\kappa_y y_j}`:
  nx + ny exponentials per wave for the origins (24 instead of 144). Cells are grouped by
  their offsets (equal to :data:`OFFSET_RTOL` of the face's size, a phase error below
  ``OFFSET_RTOL`` times :math:`|\kappa|` times the size); a face of all different cells
  (an unstructured mesh)
  takes the plain sums.

The exponentials of a complex argument are most of the time of an acoustic response; they
are formed in blocks of at most :data:`BLOCK` entries (memory independent of the number of
waves).
"""

from __future__ import annotations

import numpy as np

__all__ = ["CellOffsets", "plane_wave_sums", "BLOCK", "OFFSET_RTOL"]

#: Complex entries of a block of plane-wave values formed at once.
BLOCK = 1 << 21
#: Offsets within a cell that agree to this fraction of the face's size count as equal.
OFFSET_RTOL = 1e-13


class CellOffsets:
    """A face's quadrature points as cell origins plus offsets shared by equal cells.

    Parameters
    ----------
    x : ndarray, shape (2, cells, q)
        The quadrature points of each cell, m.

    Attributes
    ----------
    origins : ndarray, shape (2, cells)
        Each cell's first point, m.
    groups : list of (ndarray, ndarray)
        ``(cells, offsets (2, q))`` of each set of cells whose points are the same offsets
        (m) from their origins.
    worthwhile : bool
        True when the grouped sums take fewer exponentials than the plain ones (fewer than
        half: the products cost too).
    """

    def __init__(self, x: np.ndarray) -> None:
        x = np.asarray(x, dtype=float)
        if x.ndim != 3 or x.shape[0] != 2:
            raise ValueError(f"x must have shape (2, cells, q) (m), got {x.shape}")
        self.shape = x.shape[1:]
        self.origins = x[:, :, 0]
        offsets = x - self.origins[:, :, None]
        size = float(np.ptp(x.reshape(2, -1), axis=1).max()) if x.size else 0.0
        scale = OFFSET_RTOL * max(size, np.finfo(float).tiny)
        keys = np.round(offsets.transpose(1, 0, 2).reshape(x.shape[1], -1) / scale)
        _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
        inverse = inverse.ravel()
        self.groups = [(np.flatnonzero(inverse == g), offsets[:, c, :])
                       for g, c in enumerate(first)]
        cells, q = self.shape
        self.worthwhile = cells + len(self.groups) * q < cells * q / 2
        self.grid = _tensor_grid(self.origins, scale)

    def sums(self, weighted: np.ndarray, kappa: np.ndarray) -> np.ndarray:
        """``sum_q weighted[q, k] exp(-i kappa_j . x_q)``, (k, m), for ``weighted``
        (cells * q, k) in the order of the points (cell by cell) and ``kappa`` (2, m)."""
        cells, q = self.shape
        K = weighted.shape[1]
        W = np.asarray(weighted).reshape(cells, q, K)
        out = np.zeros((K, kappa.shape[1]), dtype=complex)
        step = max(1, BLOCK // max(1, cells * K))
        for a in range(0, kappa.shape[1], step):
            kap = kappa[:, a:a + step]
            e_origin = self._origin_exponentials(kap)  # (cells, m)
            for members, delta in self.groups:
                e_offset = np.exp(-1j * (delta.T @ kap))  # (q, m)
                # per offset and output the sum over the cells, (q, K, m): one product
                Wg = np.ascontiguousarray(W[members].reshape(members.size, q * K).T)
                G = (Wg @ e_origin[members]).reshape(q, K, -1)
                out[:, a:a + step] += np.einsum("qkm,qm->km", G, e_offset)
        return out

    def _origin_exponentials(self, kappa: np.ndarray) -> np.ndarray:
        """``exp(-i kappa . o_c)`` (cells, m): on a tensor grid of origins the products of
        the exponentials of its x and y lines (nx + ny exponentials per wave, not nx ny)."""
        if self.grid is None:
            return np.exp(-1j * (self.origins.T @ kappa))
        xs, ys, ix, iy = self.grid
        ex = np.exp(-1j * np.outer(xs, kappa[0]))
        ey = np.exp(-1j * np.outer(ys, kappa[1]))
        return ex[ix] * ey[iy]


def _tensor_grid(origins: np.ndarray, scale: float):
    """``(xs, ys, ix, iy)`` when the points ``origins`` (2, cells) are the nodes of a tensor
    grid, ``origins[:, c] = (xs[ix[c]], ys[iy[c]])`` (each node once, coordinates equal to
    ``scale``), else None."""
    if origins.shape[1] == 0:
        return None
    kx, ix = np.unique(np.round(origins[0] / scale), return_inverse=True)
    ky, iy = np.unique(np.round(origins[1] / scale), return_inverse=True)
    ix, iy = ix.ravel(), iy.ravel()
    if kx.size * ky.size != origins.shape[1] or np.unique(ix * ky.size + iy).size != ix.size:
        return None
    xs = np.array([origins[0, ix == i][0] for i in range(kx.size)])
    ys = np.array([origins[1, iy == j][0] for j in range(ky.size)])
    return xs, ys, ix, iy


def _exponential_sums(x: np.ndarray, weighted: np.ndarray, kappa: np.ndarray,
                      cells: CellOffsets | None) -> np.ndarray:
    """``weighted^T exp(-i x^T kappa)``: (K, m); by the cells' offsets where they pay."""
    if cells is not None and cells.worthwhile:
        return cells.sums(weighted, kappa)
    out = np.empty((weighted.shape[1], kappa.shape[1]), dtype=complex)
    step = max(1, BLOCK // max(1, x.shape[1]))
    # a C-ordered copy: the product with a transposed view took 6-15 times as long
    w_t = np.ascontiguousarray(weighted.T)
    for a in range(0, kappa.shape[1], step):
        e = np.exp(-1j * (x.T @ kappa[:, a:a + step]))
        out[:, a:a + step] = w_t @ e
    return out


def plane_wave_sums(x: np.ndarray, weighted: np.ndarray, kappa: np.ndarray,
                    cells: CellOffsets | None = None) -> np.ndarray:
    """``sum_q weighted[q, k] exp(-i kappa_j . x_q)`` for every wave vector (module
    docstring).

    Parameters
    ----------
    x : ndarray, shape (2, n_points)
        The points, m.
    weighted : ndarray, shape (n_points, K)
        Values at the points (an adjoint field times the quadrature weights).
    kappa : ndarray, shape (2, m)
        Wave vectors, rad/m.
    cells : CellOffsets, optional
        The points as cells (``x`` cell by cell): the sums by shared offsets where they pay.

    Returns
    -------
    ndarray, shape (K, m)
    """
    m = kappa.shape[1]
    half = m // 2
    if m % 2 == 0 and m > 0 and np.array_equal(kappa[:, half:], -kappa[:, :half]):
        both = _exponential_sums(x, np.hstack([weighted, np.conj(weighted)]),
                                 kappa[:, :half], cells)
        k = weighted.shape[1]
        return np.hstack([both[:k], np.conj(both[k:])])
    return _exponential_sums(x, weighted, kappa, cells)
