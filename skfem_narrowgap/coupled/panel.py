r"""Plates coupled to a narrow gap (paper section 4.3, eqs. 35-36): harmonic response.

Time dependence ``exp(i omega t)``, SI units. Each plate has its Kirchhoff matrices
:math:`K_s, M_s` (:class:`~skfem_narrowgap.fe.plate.Plate`) acting on its DOFs :math:`U` (w in m,
positive in +z); the gap (:class:`~skfem_narrowgap.fe.gap.GapFE`) has the pressure DOFs
:math:`P` (Pa). The gap opening is :math:`W = \sum_i \sigma_i w_i` with :math:`\sigma = +1` for
a plate above the gap (its +w opens the gap: one plate over a fixed wall) and :math:`\sigma =
-1` for a plate below it (stacked panels); the gap pressure pushes plate i with
:math:`\sigma_i C_i^T P` in its +w direction, :math:`C_i = \int_{gap} \phi^P w_i \, dA`
(``gap.coupling_matrix(plate.basis)``: the plate basis evaluated on the gap mesh, so plate and
gap meshes may differ and the gap may cover part of a plate only). With the gap matrix
:math:`A(\omega) = h_0 B (K_a + R) - \omega^2 h_0 \rho_0 / (n p_0) M_a` of
:mod:`skfem_narrowgap.fe.gap`:

.. math::

    (K_i - \omega^2 M_i) U_i - \sigma_i C_i^T P &= F_i, \\
    -\omega^2 \rho_0 \sum_i \sigma_i C_i U_i + A(\omega) P &= 0,

the paper's unsymmetric form (35), with :math:`\omega^2 \rho_0 C` its :math:`\omega^2 M_c`
and :math:`C^T` its :math:`K_c` (eq. 36, multiplied through by :math:`h_0 B`). Dividing the gap
rows by :math:`\omega^2 \rho_0` gives the complex-symmetric operator used here,

.. math::

    T(\omega) = \begin{bmatrix} K - \omega^2 M & -\hat C^T \\ -\hat C & G(\omega)
    \end{bmatrix}, \qquad G(\omega) = \frac{A(\omega)}{\omega^2 \rho_0}
    = g_K(\omega) (K_a + R) + g_M(\omega) M_a,

:math:`g_K = h_0 B / (\omega^2 \rho_0)`, :math:`g_M = -h_0 / (n p_0)`, :math:`\hat C = [\sigma_1
C_1, \sigma_2 C_2]`. For a uniform gap every matrix is real and frequency-independent, assembled
once on one sparsity pattern: a frequency costs a linear combination of five data arrays and one
sparse LU. Supports and open gap edges (P = 0) are eliminated.
"""

from __future__ import annotations

import copy
import numbers
import sys
import time
from collections.abc import Callable, Sequence

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from .._checks import check_finite, check_positive
from ..fe.gap import GapFE
from ..fe.plate import Plate
from .loads import BaseMotion, OuterPressure, PointForce
from .results import HarmonicResponse

__all__ = [
    "CoupledPanel",
    "PointForce",
    "OuterPressure",
    "BaseMotion",
    "HarmonicResponse",
    "PERMC_SPEC",
    "ScaledLU",
]

#: SuperLU column ordering: minimum degree on T + T^T. On the symmetrically scaled operator
#: (:class:`ScaledLU`) it keeps the diagonal pivots; on the 64 x 64 flexible panel it factors
#: 2.8-3x faster than COLAMD on the same scaled matrix and 4.7-4.9x faster than spsolve's
#: defaults on the unscaled one (``benchmarks/sweep_speed.py``). Unscaled, the same ordering
#: is far slower than COLAMD (over 30x): the scaling is what makes it work.
PERMC_SPEC = "MMD_AT_PLUS_A"
#: SuperLU diagonal pivot threshold (with ``SymmetricMode``): a diagonal pivot is kept unless
#: it is 10x smaller than the largest entry of its column in the scaled matrix.
PIVOT_THRESHOLD = 0.1


class ScaledLU:
    """LU of ``D T D`` (``D = |diag T|^(-1/2)``, SuperLU, :data:`PERMC_SPEC`) solving
    ``T x = b`` and, T being complex symmetric, ``T^T x = b`` alike.

    The scaling equilibrates the plate's mixed DOFs (w in m, slopes) and the pressure rows, so
    that the symmetric ordering keeps its diagonal pivots and the fill stays minimal.
    """

    def __init__(self, lu, d: np.ndarray):
        self.lu, self.d = lu, d

    def solve(self, b: np.ndarray) -> np.ndarray:
        """x with ``T x = b``; b of shape (n,) or (n, k)."""
        b = np.asarray(b, dtype=complex)
        d = self.d if b.ndim == 1 else self.d[:, None]
        return d * self.lu.solve(np.ascontiguousarray(d * b))


def _check_omega(omega) -> complex:
    """One angular frequency (rad/s): finite, nonzero; real ones > 0."""
    arr = np.asarray(omega)
    if isinstance(omega, bool) or arr.ndim != 0 or not np.issubdtype(arr.dtype, np.number):
        raise TypeError(f"omega must be one angular frequency (rad/s, real or complex), got "
                        f"{omega!r}")
    om = complex(arr)
    if not np.isfinite(om) or om == 0:
        raise ValueError(f"omega must be finite and nonzero (rad/s), got {omega!r}")
    if om.imag == 0 and om.real < 0:
        raise ValueError(f"omega must be > 0 rad/s when real, got {omega!r}")
    return om


def _derivative(f: Callable[[complex], complex], om: complex) -> complex:
    """f'(omega) of an analytic scalar function, five-point central difference."""
    h = 1e-3 * abs(om)
    return (f(om - 2 * h) - 8 * f(om - h) + 8 * f(om + h) - f(om + 2 * h)) / (12 * h)


class _Progress:
    """Progress reporting: None (silent), True (a stderr line), or callable(i, n, f_hz)."""

    def __init__(self, progress, label: str):
        if progress is not None and progress is not True and progress is not False \
                and not callable(progress):
            raise TypeError(f"progress must be None, True or a callable(i, n, f_hz), got "
                            f"{progress!r}")
        self.progress, self.label, self.t0 = progress, label, time.perf_counter()

    def __call__(self, i: int, n: int, f_hz: float) -> None:
        if callable(self.progress):
            self.progress(i, n, f_hz)
        elif self.progress is True:
            end = "\n" if i == n else ""
            print(f"\r{self.label}: {i}/{n}, {f_hz:.4g} Hz, "
                  f"{time.perf_counter() - self.t0:.1f} s", end=end, file=sys.stderr,
                  flush=True)


# ------------------------------------------------------------------------------- gap block
class _GapBlock:
    """G(omega) = A(omega) / (omega^2 rho0) on the free pressure DOFs."""

    def __init__(self, gap: GapFE):
        self.gap = gap
        self.free = gap.free_dofs
        self.rho0 = gap.gas.density
        if gap.uniform:
            f = self.free
            self.S = (gap.K + gap.R)[f][:, f].tocsr()
            self.Ma = gap.M[f][:, f].tocsr()

    @property
    def uniform(self) -> bool:
        return self.gap.uniform

    def scalars(self, om: complex) -> tuple[complex, complex]:
        """(g_K, g_M): G = g_K (K_a + R) + g_M M_a (uniform gap)."""
        aK, aM = self.gap.coefficients(om)
        return aK / (om**2 * self.rho0), -aM / self.rho0

    def scalar_derivatives(self, om: complex) -> tuple[complex, complex]:
        return (_derivative(lambda z: self.scalars(z)[0], om),
                _derivative(lambda z: self.scalars(z)[1], om))

    def matrix(self, om: complex) -> sp.csr_matrix:
        if self.uniform:
            gK, gM = self.scalars(om)
            return (gK * self.S + gM * self.Ma).tocsr()
        f = self.free
        return (self.gap.system_matrix(om)[f][:, f] / (om**2 * self.rho0)).tocsr()

    def derivative(self, om: complex) -> sp.csr_matrix:
        if self.uniform:
            dK, dM = self.scalar_derivatives(om)
            return (dK * self.S + dM * self.Ma).tocsr()
        h = 1e-3 * abs(om)
        m = [self.matrix(om + k * h) for k in (-2, -1, 1, 2)]
        return ((m[0] - 8 * m[1] + 8 * m[2] - m[3]) / (12 * h)).tocsr()


# ------------------------------------------------------------------------------- the system
class CoupledPanel:
    r"""One or two Kirchhoff plates coupled to a narrow gap: the operator T(omega) and the
    harmonic response (module docstring for the equations; ``exp(i omega t)``, SI units).

    Parameters
    ----------
    plate : Plate
        The plate above the gap (its +w, in m, opens the gap), e.g. a panel over a fixed wall.
    plate_bcs : dict or array_like of int or None
        Its supports: ``{boundary name: "clamped" | "simply_supported" | "free"}`` (see
        :meth:`Plate.dofs_for`) or DOF indices to fix, or None (free plate: give it springs).
    gap : GapFE
        The gap model (mesh, pressure element, h0 in m, gas, model option, open edges). Its
        mesh must lie within the plate(s); it may differ from the plate mesh.
    lower : Plate, optional
        A second plate below the gap (a stack of panels): the gap opening is ``w_upper -
        w_lower`` (both w in +z, m), and the pressure pushes the lower plate in -z.
    lower_bcs : dict or array_like of int or None
        Supports of ``lower``.

    Attributes
    ----------
    plates : list of Plate
        ``[plate]`` or ``[plate, lower]``.
    sides : tuple of int
        sigma_i: +1 (above the gap) or -1 (below).
    n : int
        Number of unknowns of T(omega) (free plate DOFs, then free pressure DOFs).

    Notes
    -----
    Point masses and springs must be added to the plates before the system is built (their
    matrices are read once). For a uniform gap the matrices are frequency-independent and
    combined per frequency with the complex scalars of
    :func:`~skfem_narrowgap.physics.narrow_gap.gap_coefficients`; a gap ``h0(x, y)`` that varies is
    re-assembled per frequency by :meth:`GapFE.system_matrix`.
    """

    def __init__(self, plate: Plate, plate_bcs, gap: GapFE, *, lower: Plate | None = None,
                 lower_bcs=None) -> None:
        if not isinstance(gap, GapFE):
            raise TypeError(f"gap must be a GapFE, got {type(gap).__name__}")
        plates = [plate] if lower is None else [plate, lower]
        for name, pl in zip(("plate", "lower"), plates, strict=False):
            if not isinstance(pl, Plate):
                raise TypeError(f"{name} must be a Plate, got {type(pl).__name__}")
        if lower is not None and lower is plate:
            raise ValueError("plate and lower must be two Plate objects (two panels)")
        self.plates = plates
        self.gap = gap
        self.sides = (1, -1)[: len(plates)]
        bcs = [plate_bcs, lower_bcs][: len(plates)]
        self.fixed = [self._fixed(pl, b, name)
                      for pl, b, name in zip(plates, bcs, ("plate_bcs", "lower_bcs"),
                                             strict=False)]
        self.free = [pl.basis.complement_dofs(f) for pl, f in zip(plates, self.fixed,
                                                                  strict=True)]
        self._K = [pl.stiffness() for pl in plates]
        self._M = [pl.mass() for pl in plates]
        self._rigid = []
        for pl in plates:
            r = np.zeros(pl.ndofs)
            r[pl.w_dofs] = 1.0
            self._rigid.append(r)
        self._Mfree = sp.block_diag([M[f][:, f] for M, f in zip(self._M, self.free,
                                                                  strict=True)], format="csr")
        self._lumped = [self._lumped_state(pl) for pl in plates]
        self._C = [gap.coupling_matrix(pl.basis).tocsr() for pl in plates]
        self._gapblock = _GapBlock(gap)
        sizes = [len(f) for f in self.free] + [len(gap.free_dofs)]
        self.offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
        self.n = int(self.offsets[-1])
        self._assemble()
        self._components: dict[str, sp.csc_matrix] = {}
        #: parameter-independent results of eigen.coupled_modes (vacuum-mode reductions),
        #: shared with the copies of with_gap_parameters()
        self._eigen_cache: dict = {}

    def with_gap_parameters(self, *, h0: float | None = None, gas=None, model=None
                            ) -> CoupledPanel:
        """The same plates and gap mesh with another uniform gap width ``h0`` (m), gas or model
        option (:meth:`GapFE.with_parameters`).

        When the gap matrices are shared (no Veijola end correction) so is everything else:
        only the complex scalars change, the cheap way to sweep gap widths or models.
        """
        gap = self.gap.with_parameters(h0=h0, gas=gas, model=model)
        if gap.K is self.gap.K and gap.M is self.gap.M and gap.R is self.gap.R:
            other = copy.copy(self)
            other.gap = gap
            other._gapblock = copy.copy(self._gapblock)
            other._gapblock.gap = gap
            other._gapblock.rho0 = gap.gas.density
            return other
        lower = self.plates[1] if len(self.plates) > 1 else None
        return CoupledPanel(self.plates[0], self.fixed[0], gap, lower=lower,
                            lower_bcs=self.fixed[1] if lower is not None else None)

    @staticmethod
    def _lumped_state(plate: Plate) -> tuple:
        return (tuple(plate.point_masses), tuple(plate.springs))

    def _check_plates_unchanged(self) -> None:
        """Raise if a point mass or spring was added to a plate after this system was built
        (its matrices were read once, at construction)."""
        for i, pl in enumerate(self.plates):
            if self._lumped_state(pl) != self._lumped[i]:
                raise ValueError(
                    f"plate {i} has point masses or springs added after the CoupledPanel was "
                    "built; the system holds the matrices it was built with. Add them first, "
                    "then build the CoupledPanel again")

    @staticmethod
    def _fixed(plate: Plate, bcs, name: str) -> np.ndarray:
        if bcs is None:
            return np.zeros(0, dtype=int)
        if isinstance(bcs, dict):
            return plate.dofs_for(bcs)
        d = np.asarray(bcs)
        if d.ndim != 1 or (d.size and not np.issubdtype(d.dtype, np.integer)):
            raise TypeError(f"{name} must be a dict of edge conditions or a 1-D array of DOF "
                            f"indices, got {bcs!r}")
        if d.size and (d.min() < 0 or d.max() >= plate.ndofs):
            raise ValueError(f"{name}: DOF indices must lie in [0, {plate.ndofs - 1}]")
        return np.unique(d.astype(int))

    # ---------------------------------------------------------------- matrices
    def _blocks(self) -> dict[str, sp.spmatrix]:
        """The frequency-independent pieces of T on the free DOFs, each (n, n)."""
        npl = len(self.plates)
        g = self._gapblock
        ng = len(self.gap.free_dofs)
        gf = self.gap.free_dofs

        def diag(mats, gapmat=None):
            blocks = [m[f][:, f] for m, f in zip(mats, self.free, strict=True)]
            blocks.append(sp.csr_matrix((ng, ng)) if gapmat is None else gapmat)
            return sp.block_diag(blocks, format="csr")

        out = {"K": diag(self._K), "M": diag(self._M)}
        Chat = sp.hstack([s * C[gf][:, f] for s, C, f in
                          zip(self.sides, self._C, self.free, strict=True)]).tocsr()
        npd = int(self.offsets[npl])
        cpl = sp.bmat([[sp.csr_matrix((npd, npd)), -Chat.T], [-Chat, None]], format="csr")
        out["C"] = cpl
        self._Chat = Chat
        if g.uniform:
            z = [sp.csr_matrix((len(f), len(f))) for f in self.free]
            out["S"] = sp.block_diag([*z, g.S], format="csr")
            out["Ma"] = sp.block_diag([*z, g.Ma], format="csr")
        return out

    def _assemble(self) -> None:
        """One CSC sparsity pattern for all pieces, and each piece's data on it."""
        blocks = self._blocks()
        n = self.n
        names = list(blocks)
        coo = [blocks[k].tocoo() for k in names]
        if not self._gapblock.uniform:  # room for the gap block assembled per frequency
            gf = self.gap.free_dofs
            pat = abs(self.gap.K[gf][:, gf]) + abs(self.gap.M[gf][:, gf])
            pat = pat.tocoo()
            o = self.offsets[-2]
            coo.append(sp.coo_matrix((np.ones(pat.nnz), (pat.row + o, pat.col + o)),
                                     shape=(n, n)))
        eye = sp.eye(n, format="coo")
        coo.append(sp.coo_matrix((np.zeros(n), (eye.row, eye.col)), shape=(n, n)))
        keys = [c.col.astype(np.int64) * n + c.row for c in coo]
        uniq, inverse = np.unique(np.concatenate(keys), return_inverse=True)
        self._indptr = np.searchsorted(uniq // n, np.arange(n + 1)).astype(np.int32)
        self._indices = (uniq % n).astype(np.int32)
        self._data = {}
        start = 0
        for k, c in zip(names, coo, strict=False):
            idx = inverse[start:start + c.nnz]
            self._data[k] = np.bincount(idx, weights=c.data, minlength=uniq.size)
            start += c.nnz
        self.nnz = int(uniq.size)
        self._cols = (uniq // n).astype(np.int64)
        self._diag_slots = np.searchsorted(uniq, np.arange(n, dtype=np.int64) * (n + 1))
        if not self._gapblock.uniform:
            o = int(self.offsets[-2])
            gkeys = keys[-2]
            self._gap_slots = np.searchsorted(uniq, gkeys)
            self._gap_rowcol = ((gkeys % n) - o, (gkeys // n) - o)

    def _csc(self, data: np.ndarray) -> sp.csc_matrix:
        return sp.csc_matrix((data, self._indices.copy(), self._indptr.copy()),
                             shape=(self.n, self.n))

    def matrix(self, omega: complex, form: str = "symmetric") -> sp.csc_matrix:
        r"""The coupled operator on the free DOFs at angular frequency ``omega`` (rad/s).

        Parameters
        ----------
        omega : float or complex
            Angular frequency, rad/s (``exp(i omega t)``; complex for eigenvalue searches).
        form : {"symmetric", "paper"}
            ``"symmetric"``: :math:`T(\omega)` of the module docstring, complex symmetric
            (``T.T == T``); ``"paper"``: the unsymmetric form (35), gap rows
            :math:`-\omega^2 \rho_0 \hat C U + A P` (N m per unit pressure row).

        Returns
        -------
        scipy.sparse.csc_matrix
            Shape (n, n), unknowns ordered as :meth:`split` expects.
        """
        om = _check_omega(omega)
        self._check_plates_unchanged()
        if form not in ("symmetric", "paper"):
            raise ValueError(f"form must be 'symmetric' or 'paper', got {form!r}")
        T = self._csc(self._combine(om))
        if form == "paper":
            o = int(self.offsets[-2])
            scale = np.ones(self.n, dtype=complex)
            scale[o:] = om**2 * self._gapblock.rho0
            T = (sp.diags(scale) @ T).tocsc()
        return T

    def _combine(self, om: complex, coefficients=None) -> np.ndarray:
        d = self._data
        c = self.coefficients(om) if coefficients is None else coefficients
        data = c["K"] * d["K"] + c["M"] * d["M"] + d["C"]
        if self._gapblock.uniform:
            data = data + c["S"] * d["S"] + c["Ma"] * d["Ma"]
        else:
            data = data.astype(complex)
            G = self._gapblock.matrix(om)
            r, col = self._gap_rowcol
            data[self._gap_slots] += np.asarray(G[r, col]).ravel()
        return data

    def coefficients(self, omega: complex) -> dict[str, complex]:
        """The complex scalars of T(omega) = K - omega^2 M + C + g_K S + g_M M_a (uniform gap):
        ``{"K": 1, "M": -omega^2, "S": g_K (m^3/kg ... 1/(Pa m^-1)), "Ma": g_M}``; see the
        module docstring for g_K = h0 B / (omega^2 rho0) and g_M = -h0 / (n p0)."""
        om = complex(omega)
        c = {"K": 1.0, "M": -om**2}
        if self._gapblock.uniform:
            c["S"], c["Ma"] = self._gapblock.scalars(om)
        return c

    def derivative(self, omega: complex) -> sp.csc_matrix:
        """dT/domega (s, per unit of T) at ``omega`` (rad/s), for Newton-type eigen solvers."""
        om = _check_omega(omega)
        d = self._data
        data = -2 * om * d["M"]
        g = self._gapblock
        if g.uniform:
            dK, dM = g.scalar_derivatives(om)
            data = data + dK * d["S"] + dM * d["Ma"]
        else:
            data = data.astype(complex)
            G = g.derivative(om)
            r, col = self._gap_rowcol
            data[self._gap_slots] += np.asarray(G[r, col]).ravel()
        return self._csc(data)

    def _component(self, name: str) -> sp.csc_matrix:
        if name not in self._components:
            self._components[name] = self._csc(self._data[name])
        return self._components[name]

    def _forms(self, x: np.ndarray) -> dict[str, complex]:
        """The bilinear forms x^T M_k x of the frequency-independent pieces (no conjugate)."""
        return {k: complex(x @ (self._component(k) @ x)) for k in self._data}

    def _functional(self, om: complex, forms: dict[str, complex], x: np.ndarray) -> complex:
        """x^T T(omega) x from the forms of :meth:`_forms`."""
        c = self.coefficients(om)
        out = forms["C"] + sum(c[k] * forms[k] for k in c)
        if not self._gapblock.uniform:
            xp = x[self.offsets[-2]:]
            out += complex(xp @ (self._gapblock.matrix(om) @ xp))
        return out

    def factorize(self, omega: complex) -> ScaledLU:
        """Sparse LU of T(omega) (``omega`` in rad/s), symmetrically scaled; see
        :class:`ScaledLU`."""
        return self._factor(self._combine(_check_omega(omega)))

    def _factor(self, data: np.ndarray) -> ScaledLU:
        diag = np.abs(data[self._diag_slots])
        diag = np.maximum(diag, 1e-300 + 1e-14 * diag.max())
        d = 1.0 / np.sqrt(diag)
        scaled = data * (d[self._indices] * d[self._cols])
        lu = splu(self._csc(scaled), permc_spec=PERMC_SPEC, diag_pivot_thresh=PIVOT_THRESHOLD,
                  options={"SymmetricMode": True})
        return ScaledLU(lu, d)

    # ---------------------------------------------------------------- DOF bookkeeping
    def split(self, x: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
        """Free-DOF vector(s) (n,) or (n, k) -> (plate DOF vectors, full pressure DOFs).

        Eliminated DOFs are zero: supports (w = 0 relative to the base) and open gap edges
        (P = 0). Plate vectors have ``plate.ndofs`` rows, the pressure ``gap.basis.N``.
        """
        x = np.asarray(x)
        if x.shape[0] != self.n:
            raise ValueError(f"x must have {self.n} rows (the free DOFs), got {x.shape}")
        tail = x.shape[1:]
        plates = []
        for i, pl in enumerate(self.plates):
            u = np.zeros((pl.ndofs, *tail), dtype=x.dtype)
            u[self.free[i]] = x[self.offsets[i]:self.offsets[i + 1]]
            plates.append(u)
        P = np.zeros((self.gap.basis.N, *tail), dtype=x.dtype)
        P[self.gap.free_dofs] = x[self.offsets[-2]:]
        return plates, P

    def join(self, plates: Sequence[np.ndarray], pressure: np.ndarray | None = None
             ) -> np.ndarray:
        """Inverse of :meth:`split`: full plate DOF vectors (and pressure) -> free vector."""
        if len(plates) != len(self.plates):
            raise ValueError(f"need {len(self.plates)} plate vectors, got {len(plates)}")
        parts = [np.asarray(u)[f] for u, f in zip(plates, self.free, strict=True)]
        ng = len(self.gap.free_dofs)
        parts.append(np.zeros((ng, *np.shape(parts[0])[1:]), dtype=parts[0].dtype)
                     if pressure is None else np.asarray(pressure)[self.gap.free_dofs])
        return np.concatenate(parts)

    def gap_pressure(self, omega: complex, plates: Sequence[np.ndarray]) -> np.ndarray:
        """The pressure DOFs (Pa) that the plate motion ``plates`` (full DOF vectors, m)
        drives in the gap at ``omega`` (rad/s): ``G(omega) P = C_hat U``."""
        om = _check_omega(omega)
        x = self.join(plates)
        npd = int(self.offsets[-2])
        rhs = self._Chat @ x[:npd]
        Pf = splu(self._gapblock.matrix(om).tocsc()).solve(np.asarray(rhs, dtype=complex))
        P = np.zeros(self.gap.basis.N, dtype=complex)
        P[self.gap.free_dofs] = Pf
        return P

    # ---------------------------------------------------------------- harmonic response
    def _load_rhs(self, loads, om: complex) -> np.ndarray:
        plates = [np.zeros(pl.ndofs, dtype=complex) for pl in self.plates]
        for ld in loads:
            if isinstance(ld, BaseMotion):
                for i in range(len(self.plates)):
                    plates[i] += ld.vector(self, i, om)
            else:
                i = ld.plate
                if isinstance(i, bool) or not isinstance(i, numbers.Integral) \
                        or not 0 <= i < len(self.plates):
                    raise ValueError(f"{type(ld).__name__}.plate must be an index in "
                                     f"[0, {len(self.plates) - 1}], got {i!r}")
                plates[i] += ld.vector(self, int(i), om)
        return self.join(plates)

    def harmonic_response(self, frequency_hz, load, *, plate_points=None,
                          pressure_points=None, fields: bool = True,
                          progress=None) -> HarmonicResponse:
        """Steady-state response to a harmonic load over a frequency sweep.

        Parameters
        ----------
        frequency_hz : array_like
            Frequencies f > 0 in Hz (omega = 2 pi f, ``exp(i omega t)``).
        load : PointForce, OuterPressure, BaseMotion or sequence of them
            The excitation (loads of one kind add; a base motion may not be combined with
            forces, since its displacements are absolute).
        plate_points : array_like or sequence of array_like, optional
            Points (shape (2, k), m) where w is returned: one array for a single plate,
            a sequence (one array or None per plate) for a stack.
        pressure_points : array_like, optional
            Points (2, k) in the gap (m) where the pressure (Pa) is returned.
        fields : bool
            Keep the full displacement and pressure fields (memory: n_f x DOFs complex).
        progress : None, True or callable(i, n, f_hz)
            True prints a progress line on stderr; a callable is called after every
            frequency.

        Returns
        -------
        HarmonicResponse
        """
        f = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
        if f.ndim != 1 or f.size == 0:
            raise ValueError(f"frequency_hz must be a non-empty 1-D array (Hz), got shape "
                             f"{f.shape}")
        check_positive("frequency_hz", f, "Hz")
        self._check_plates_unchanged()
        loads = [load] if isinstance(load, PointForce | OuterPressure | BaseMotion) \
            else list(load)
        if not loads or not all(isinstance(ld, PointForce | OuterPressure | BaseMotion)
                                for ld in loads):
            raise TypeError("load must be a PointForce, OuterPressure, BaseMotion or a "
                            f"non-empty sequence of them, got {load!r}")
        bases = [ld for ld in loads if isinstance(ld, BaseMotion)]
        if bases and len(loads) > 1:
            raise ValueError("a BaseMotion cannot be combined with other loads (its "
                             "displacements are absolute); run two sweeps and add them")
        probes = self._plate_probes(plate_points)
        pprobe = None
        if pressure_points is not None:
            pts = np.asarray(check_finite("pressure_points", pressure_points), dtype=float)
            if pts.ndim != 2 or pts.shape[0] != 2:
                raise ValueError(f"pressure_points must have shape (2, k) (m), got "
                                 f"{pts.shape}")
            pprobe = self.gap.basis.probes(pts).tocsr()
        base_amp = bases[0].amplitude if bases else 0.0
        report = _Progress(progress, "harmonic response")
        nf = f.size
        U = [np.zeros((nf, pl.ndofs), dtype=complex) for pl in self.plates] if fields else None
        P = np.zeros((nf, self.gap.basis.N), dtype=complex) if fields else None
        w = [np.zeros((nf, 0 if pr is None else pr.shape[0]), dtype=complex) for pr in probes]
        p = np.zeros((nf, 0 if pprobe is None else pprobe.shape[0]), dtype=complex)
        static = {i for i, ld in enumerate(loads) if not isinstance(ld, BaseMotion)}
        rhs_static = self._load_rhs([loads[i] for i in static], 1.0) if static else None
        t0 = time.perf_counter()
        for k, fk in enumerate(f):
            om = 2 * np.pi * fk
            rhs = rhs_static if rhs_static is not None else self._load_rhs(loads, om)
            x = self._factor(self._combine(om)).solve(rhs)
            plates, pk = self.split(x)
            if bases:
                plates = [u + base_amp * r for u, r in zip(plates, self._rigid, strict=True)]
            for i, u in enumerate(plates):
                if fields:
                    U[i][k] = u
                if probes[i] is not None:
                    w[i][k] = probes[i] @ u
            if fields:
                P[k] = pk
            if pprobe is not None:
                p[k] = pprobe @ pk
            report(k + 1, nf, fk)
        amp = loads[0].amplitude if len(loads) == 1 else 1.0
        return HarmonicResponse(f, U, P, w, p, loads[0].unit, time.perf_counter() - t0,
                                complex(amp))

    def _plate_probes(self, plate_points) -> list:
        npl = len(self.plates)
        if plate_points is None:
            return [None] * npl
        if npl == 1 and not (isinstance(plate_points, list | tuple)
                             and len(plate_points) == 1 and np.ndim(plate_points[0]) == 2):
            plate_points = [plate_points]
        if len(plate_points) != npl:
            raise ValueError(f"plate_points must give one array (2, k) or None per plate "
                             f"({npl}), got {len(plate_points)}")
        return [None if pts is None else self.plates[i].probes(pts)
                for i, pts in enumerate(plate_points)]

    def __repr__(self) -> str:
        kind = "plate over a wall" if len(self.plates) == 1 else "two plates"
        return f"CoupledPanel({kind}, n = {self.n}, nnz = {self.nnz}, {self.gap!r})"
