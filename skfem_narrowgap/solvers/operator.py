r"""The contract between the finite element models and the solvers: a split-form operator.

Every model of the package (a gap alone, one plate over a wall, stacked plates) presents
itself to the solvers as a :class:`SplitOperator`,

.. math:: T(\omega) = \sum_k f_k(\omega) A_k \; [+ R(\omega)],

with fixed sparse matrices :math:`A_k` (:class:`Term`), scalar functions :math:`f_k` and
their derivatives, the unknowns' layout (:class:`DofMap`: which field, which of its DOFs are
kept), and right-hand sides of the same split kind (:class:`SplitVector`,
:math:`b(\omega) = \sum_j g_j(\omega) b_j`). This is the form that SLEPc's NEP solvers
("split form") and model reduction (pyMOR's ``LincombOperator``) take: solvers see only
matrices and scalar functions, never a gas, a mesh or a plate.

:math:`R(\omega)` (:class:`Remainder`) is the part that is not separable: a gap whose width
varies with the viscothermal model, re-assembled per frequency. Operators without one are
:attr:`SplitOperator.is_split`; methods that need the split form (projection onto a reduced
basis) say so.

All terms live on one CSC sparsity pattern, the union of theirs with the diagonal: a
frequency costs a linear combination of the terms' data arrays. Units are those of the model
(each term's docstring in the model that builds it); the time convention is
``exp(i omega t)``, omega in rad/s, complex for eigenvalue searches.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .coefficients import Scalar, constant
from .linalg import STENCIL, ScaledLU, check_omega, derivative, stencil_slope, stencil_step

__all__ = ["Field", "DofMap", "Term", "Remainder", "SplitVector", "SplitOperator"]


@dataclass(frozen=True)
class Term:
    """One term ``f(omega) A`` of a split operator.

    Parameters
    ----------
    name : str
        The name of the matrix in the model (e.g. ``"K"``, ``"M"``).
    matrix : scipy.sparse matrix
        ``A``, shape (n, n) on the operator's unknowns.
    coefficient : callable
        ``f(omega)`` (complex omega in rad/s -> complex).
    derivative : callable, optional
        ``f'(omega)``; default: the coefficient's own ``derivative`` method if it has one
        (:func:`~skfem_narrowgap.solvers.coefficients.constant`,
        :data:`~skfem_narrowgap.solvers.coefficients.minus_omega_squared`), else the
        five-point difference of :func:`~skfem_narrowgap.solvers.linalg.derivative` (relative
        error about 1e-12).
    """

    name: str
    matrix: sp.spmatrix
    coefficient: Scalar
    derivative: Scalar | None = None

    def slope(self, omega: complex) -> complex:
        """``f'(omega)``."""
        if self.derivative is not None:
            return self.derivative(omega)
        own = getattr(self.coefficient, "derivative", None)
        if callable(own):
            return own(omega)
        return derivative(self.coefficient, omega)


@dataclass(frozen=True)
class Remainder:
    """The non-separable part ``R(omega)`` of an operator.

    Parameters
    ----------
    pattern : scipy.sparse matrix
        Shape (n, n): every entry ``R(omega)`` can have is a stored entry here.
    matrix : callable
        ``omega -> R(omega)`` (scipy.sparse, (n, n), within ``pattern``).
    derivative : callable, optional
        ``omega -> R'(omega)``; default the five-point difference of ``matrix``.
    """

    pattern: sp.spmatrix
    matrix: Callable[[complex], sp.spmatrix]
    derivative: Callable[[complex], sp.spmatrix] | None = None

    def slope(self, omega: complex) -> sp.spmatrix:
        """``R'(omega)``."""
        if self.derivative is not None:
            return self.derivative(omega)
        h = stencil_step(omega)
        return stencil_slope([self.matrix(omega + k * h) for k in STENCIL], h)


@dataclass(frozen=True)
class Field:
    """A field of the unknowns: ``size`` DOFs, of which ``free`` (indices) are unknowns each
    and each group of ``tied`` (a tuple of index arrays) shares one unknown.

    The field's unknowns are the free DOFs in order, then one per tied group (a lumped gap
    edge: its rim at one uniform pressure). A DOF in neither is eliminated (zero). A tied
    group's unknown is the value of every DOF of the group; its row of the operator is the
    sum of the rows of the group's DOFs (the test function 1 on the group).
    """

    name: str
    size: int
    free: np.ndarray
    tied: tuple = ()

    def __post_init__(self) -> None:
        groups = tuple(np.asarray(g, dtype=np.int64).ravel() for g in self.tied)
        object.__setattr__(self, "tied", groups)
        if not groups:
            return
        every = np.concatenate([np.asarray(self.free, dtype=np.int64), *groups])
        if every.size and (every.min() < 0 or every.max() >= self.size):
            raise ValueError(f"field {self.name!r}: a free or tied DOF index is outside "
                             f"[0, {self.size - 1}]")
        if np.unique(every).size != every.size:
            raise ValueError(f"field {self.name!r}: a DOF is free and tied, or in two tied "
                             "groups (each DOF has at most one unknown)")
        for k, g in enumerate(groups):
            if g.size == 0:
                raise ValueError(f"field {self.name!r}: tied group {k} is empty")

    @property
    def n_unknowns(self) -> int:
        """The field's unknowns: its free DOFs plus one per tied group."""
        return len(self.free) + len(self.tied)


class DofMap:
    """Layout of an operator's unknowns: fields one after the other, each its free DOFs.

    Eliminated DOFs (supports, open gap edges) are zero in the full field vectors.

    Parameters
    ----------
    fields : sequence of Field
    """

    def __init__(self, fields: Sequence[Field]) -> None:
        self.fields = tuple(fields)
        names = [f.name for f in self.fields]
        if len(set(names)) != len(names):
            raise ValueError(f"field names must differ, got {names}")
        sizes = [f.n_unknowns for f in self.fields]
        self.offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
        self.n = int(self.offsets[-1])

    @property
    def names(self) -> list[str]:
        """The field names, in order."""
        return [f.name for f in self.fields]

    def index(self, name: str) -> int:
        """Position of field ``name``."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no field {name!r}; the fields are {self.names}") from None

    def block(self, name: str) -> slice:
        """The unknowns of field ``name``, a slice of the operator's rows."""
        i = self.index(name)
        return slice(int(self.offsets[i]), int(self.offsets[i + 1]))

    def split(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """Unknowns ``x`` (n,) or (n, k) -> ``{field: full DOF vector(s)}`` (zeros where
        eliminated; every DOF of a tied group takes the group's unknown)."""
        x = np.asarray(x)
        if x.shape[0] != self.n:
            raise ValueError(f"x must have {self.n} rows (the unknowns), got {x.shape}")
        out = {}
        for f in self.fields:
            u = np.zeros((f.size, *x.shape[1:]), dtype=x.dtype)
            xf = x[self.block(f.name)]
            nf = len(f.free)
            u[f.free] = xf[:nf]
            for k, group in enumerate(f.tied):
                u[group] = xf[nf + k]
            out[f.name] = u
        return out

    def join(self, parts: Mapping[str, np.ndarray]) -> np.ndarray:
        """Inverse of :meth:`split`; a field missing from ``parts`` is zero. A tied group's
        unknown is the value of the group's first DOF (the DOFs of a group should be equal,
        as :meth:`split` makes them)."""
        unknown = set(parts) - set(self.names)
        if unknown:
            raise KeyError(f"no field {sorted(unknown)}; the fields are {self.names}")
        given = [np.asarray(v) for v in parts.values()]
        tail = given[0].shape[1:] if given else ()
        dtype = np.result_type(*given) if given else float
        x = np.zeros((self.n, *tail), dtype=dtype)
        for f in self.fields:
            if f.name in parts:
                v = np.asarray(parts[f.name])
                if v.shape[0] != f.size:
                    raise ValueError(f"field {f.name!r} has {f.size} DOFs, got {v.shape}")
                block = self.block(f.name)
                nf = len(f.free)
                x[block.start:block.start + nf] = v[f.free]
                for k, group in enumerate(f.tied):
                    x[block.start + nf + k] = v[group[0]]
        return x

    def restriction(self, name: str) -> sp.csr_matrix:
        """The matrix (size x n) taking the unknowns to field ``name``'s full DOF vector, so
        that a functional on the field (a probe ``P``, shape (k, size)) acts on the unknowns
        as ``P @ restriction(name)``; a tied group's column has a one at each of its DOFs."""
        f = self.fields[self.index(name)]
        o = int(self.offsets[self.index(name)])
        nf = len(f.free)
        rows = [np.asarray(f.free, dtype=np.int64), *f.tied]
        cols = [o + np.arange(nf), *(np.full(g.size, o + nf + k) for k, g in
                                     enumerate(f.tied))]
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        return sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(f.size, self.n))


@dataclass(frozen=True)
class SplitVector:
    """A right-hand side ``b(omega) = sum_j g_j(omega) b_j`` (``vectors[j]`` has n rows)."""

    vectors: tuple[np.ndarray, ...]
    coefficients: tuple[Scalar, ...]

    def __call__(self, omega: complex) -> np.ndarray:
        """``b(omega)``."""
        out = 0
        for g, b in zip(self.coefficients, self.vectors, strict=True):
            out = out + g(omega) * b
        return np.asarray(out, dtype=complex)

    @classmethod
    def fixed(cls, b: np.ndarray) -> SplitVector:
        """A frequency-independent right-hand side."""
        return cls((np.asarray(b),), (constant(1.0),))


@dataclass
class _Pattern:
    """The common CSC pattern and each term's entries in it: ``(slots, values)``, the
    positions in the pattern's data and the values there (memory: a gap matrix has a small
    part of a coupled panel's entries; the index arrays in the smallest integer type)."""

    indptr: np.ndarray
    indices: np.ndarray
    data: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)
    sorted_keys: np.ndarray | None = None  # built on the first scatter of a remainder

    def columns(self) -> np.ndarray:
        """The column of every stored entry (a new array)."""
        return np.repeat(np.arange(self.indptr.size - 1), np.diff(self.indptr))

    def keys(self, n: int) -> np.ndarray:
        """``col * n + row`` of every stored entry, sorted; kept after the first call (only
        an operator with a remainder, scattered at every omega, asks for them)."""
        if self.sorted_keys is None:
            self.sorted_keys = self.columns().astype(np.int64) * n + self.indices
        return self.sorted_keys


class SplitOperator:
    r"""``T(omega) = sum_k f_k(omega) A_k [+ R(omega)]`` on the unknowns of ``dofs``.

    Parameters
    ----------
    terms : sequence of Term
        The separable terms.
    dofs : DofMap
        The unknowns' layout; its ``n`` is the size of every matrix.
    remainder : Remainder, optional
        The non-separable part.
    symmetric : bool
        True when ``T(omega)^T = T(omega)`` (complex symmetric: left eigenvectors equal
        right ones).

    Notes
    -----
    Everything a solver needs: :meth:`matrix`, :meth:`derivative`, :meth:`factorize`, the
    quadratic forms of :meth:`functional` (for Rayleigh-type eigen iterations) and the
    terms themselves (for projection onto a reduced basis).
    """

    def __init__(self, terms: Sequence[Term], dofs: DofMap, *,
                 remainder: Remainder | None = None, symmetric: bool = True) -> None:
        self.terms = tuple(terms)
        self.dofs = dofs
        self.remainder = remainder
        self.symmetric = bool(symmetric)
        n = self.n
        for t in self.terms:
            if t.matrix.shape != (n, n):
                raise ValueError(f"term {t.name!r} has shape {t.matrix.shape}, the operator "
                                 f"({n}, {n})")
        self._pattern = self._build_pattern()

    # ------------------------------------------------------------------ structure
    @property
    def n(self) -> int:
        """Number of unknowns."""
        return self.dofs.n

    @property
    def is_split(self) -> bool:
        """True when there is no non-separable remainder."""
        return self.remainder is None

    @property
    def names(self) -> list[str]:
        """The names of the terms, in order."""
        return [t.name for t in self.terms]

    def term(self, name: str) -> Term:
        """The term called ``name``."""
        for t in self.terms:
            if t.name == name:
                return t
        raise KeyError(f"no term {name!r}; the terms are {self.names}")

    def with_coefficients(self, coefficients: Mapping[str, Scalar]) -> SplitOperator:
        """The same matrices (shared, not copied) with other scalar functions for the terms
        named in ``coefficients`` (their derivatives then by finite differences)."""
        unknown = set(coefficients) - set(self.names)
        if unknown:
            raise KeyError(f"no term {sorted(unknown)}; the terms are {self.names}")
        other = copy.copy(self)
        other.terms = tuple(Term(t.name, t.matrix, coefficients[t.name]) if t.name in
                            coefficients else t for t in self.terms)
        return other

    @property
    def nnz(self) -> int:
        """Stored entries of the common pattern."""
        return int(self._pattern.indices.size)

    def _build_pattern(self) -> _Pattern:
        n = self.n
        coo = [sp.coo_matrix(t.matrix) for t in self.terms]
        extra = [sp.coo_matrix((np.ones(n), (np.arange(n), np.arange(n))), shape=(n, n))]
        if self.remainder is not None:
            extra.append(sp.coo_matrix(self.remainder.pattern))
        keys = [c.col.astype(np.int64) * n + c.row for c in coo + extra]
        uniq, inverse = np.unique(np.concatenate(keys), return_inverse=True)
        index = np.int32 if max(n, uniq.size) < np.iinfo(np.int32).max else np.int64
        pat = _Pattern(indptr=np.searchsorted(uniq // n, np.arange(n + 1)).astype(index),
                       indices=(uniq % n).astype(index))
        del keys
        start = 0
        for c in coo:
            idx = inverse[start:start + c.nnz]
            slots, local = np.unique(idx, return_inverse=True)  # duplicates summed
            values = (np.bincount(local, weights=c.data, minlength=slots.size)
                      if not np.iscomplexobj(c.data) else
                      np.bincount(local, weights=c.data.real, minlength=slots.size)
                      + 1j * np.bincount(local, weights=c.data.imag, minlength=slots.size))
            pat.data.append((slots.astype(index), values))
            start += c.nnz
        return pat

    def _csc(self, data: np.ndarray) -> sp.csc_matrix:
        p = self._pattern
        return sp.csc_matrix((data, p.indices.copy(), p.indptr.copy()), shape=(self.n, self.n))

    def _scatter(self, data: np.ndarray, R: sp.spmatrix) -> np.ndarray:
        """``data`` plus the entries of the sparse ``R`` (within the pattern)."""
        c = sp.coo_matrix(R)
        slots = np.searchsorted(self._pattern.keys(self.n),
                                c.col.astype(np.int64) * self.n + c.row)
        data = data.astype(np.result_type(data.dtype, c.data.dtype, np.complex128))
        np.add.at(data, slots, c.data)
        return data

    # ------------------------------------------------------------------ evaluation
    def coefficients(self, omega: complex) -> np.ndarray:
        """``[f_k(omega)]`` in the order of :attr:`terms`."""
        return np.array([complex(t.coefficient(omega)) for t in self.terms])

    def coefficient_derivatives(self, omega: complex) -> np.ndarray:
        """``[f_k'(omega)]``."""
        return np.array([complex(t.slope(omega)) for t in self.terms])

    def _data(self, c: np.ndarray) -> np.ndarray:
        out = np.zeros(self.nnz, dtype=complex if np.iscomplexobj(c) else float)
        for ck, (slots, values) in zip(c, self._pattern.data, strict=True):
            if ck != 0:
                out[slots] += ck * values  # slots are distinct within a term
        return out

    def matrix(self, omega: complex) -> sp.csc_matrix:
        """``T(omega)`` (CSC, (n, n)); ``omega`` in rad/s, real > 0 or complex."""
        om = check_omega(omega)
        data = self._data(self.coefficients(om))
        if self.remainder is not None:
            data = self._scatter(data, self.remainder.matrix(om))
        return self._csc(data)

    def derivative(self, omega: complex) -> sp.csc_matrix:
        """``T'(omega) = sum_k f_k'(omega) A_k [+ R'(omega)]`` (CSC, per rad/s)."""
        om = check_omega(omega)
        data = self._data(self.coefficient_derivatives(om))
        if self.remainder is not None:
            data = self._scatter(data, self.remainder.slope(om))
        return self._csc(data)

    def factorize(self, omega: complex) -> ScaledLU:
        """Sparse LU of ``T(omega)`` (:class:`~skfem_narrowgap.solvers.linalg.ScaledLU`)."""
        return ScaledLU(self.matrix(omega))

    def solve(self, omega: complex, b: np.ndarray) -> np.ndarray:
        """``x`` with ``T(omega) x = b`` (one factorization; b of shape (n,) or (n, k))."""
        return self.factorize(omega).solve(b)

    # ------------------------------------------------------------------ quadratic forms
    def quadratic_forms(self, x: np.ndarray) -> np.ndarray:
        """``[x^T A_k x]`` (no complex conjugate), for :meth:`functional`."""
        x = np.asarray(x)
        return np.array([complex(x @ (t.matrix @ x)) for t in self.terms])

    def functional(self, omega: complex, x: np.ndarray,
                   forms: np.ndarray | None = None) -> complex:
        """``x^T T(omega) x`` (no conjugate); pass ``forms = quadratic_forms(x)`` to evaluate
        it at many omega for the cost of the scalar functions (plus the remainder's)."""
        if forms is None:
            forms = self.quadratic_forms(x)
        out = complex(np.dot(self.coefficients(omega), forms))
        if self.remainder is not None:
            out += complex(x @ (self.remainder.matrix(omega) @ x))
        return out

    def residual_norm(self, omega: complex, x: np.ndarray, b: np.ndarray | None = None
                      ) -> float:
        """Relative residual of the scaled system: ``|D (T x - b)| / (|D T D|_F |x / D|)``
        with ``D = |diag T|^(-1/2)`` (``b = 0`` for an eigenvector)."""
        T = self.matrix(omega)
        d = 1.0 / np.sqrt(np.maximum(np.abs(T.diagonal()), 1e-300))
        r = T @ x if b is None else T @ x - b
        p = self._pattern
        norm_T = np.sqrt(np.sum(np.abs(T.data * d[p.indices] * d[p.columns()]) ** 2))
        return float(np.linalg.norm(d * r) / (norm_T * np.linalg.norm(x / d)))

    def __repr__(self) -> str:
        rem = "" if self.remainder is None else " + R(omega)"
        return (f"SplitOperator(n = {self.n}, nnz = {self.nnz}, T = "
                f"{' + '.join(f'f({t.name}) {t.name}' for t in self.terms)}{rem}, fields = "
                f"{self.dofs.names})")
