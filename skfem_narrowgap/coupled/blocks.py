r"""The block contract: one physics part of a coupled system, and the blocks of the package
that act on the structures only (hold-down springs, a structural loss factor).

Time dependence ``exp(i omega t)``, SI units. A coupled system
(:class:`~skfem_narrowgap.coupled.panel.CoupledPanel`) is its structures (the fields
``"plate i"``: stiffness ``K`` and mass ``M`` of each, supports eliminated) and a list of
blocks. Each block may bring

* its own unknowns (``fields``: a gap's pressure, a face's radiation coordinates, a lumped
  element's displacement), placed after the structures' in the order of the blocks;
* terms :math:`f_k(\omega) A_k` of the operator on all unknowns (``terms``), and a part that
  is not separable (``remainder``: a gap whose width varies);
* stiffness on the structures' unknowns that belongs to their vacuum modes
  (``structure_stiffness``: springs between structures);
* right-hand sides under a unit base motion (``base_vectors``: a radiating face sees the
  absolute motion);
* an exact reduction onto the structures' vacuum modes for the eigen search
  (``reduction``; without it the search eliminates the block's unknowns by one sparse LU
  per frequency, exact too, only slower);
* a lower bound of the natural frequencies of its own unknowns (``lowest_frequency``: a
  lumped resonator tuned below the structures' first vacuum mode), below which the eigen
  search starts; a block with a resonance of its own must give it, or modes below the
  structures' lowest vacuum frequency / 16 may be missed.

:class:`Block` states the methods; every block implements them all (an empty list or None
where it brings nothing), so that the system never asks what kind of block it holds. A new
physics term is one new block class, in its own module, with its tests.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
import scipy.sparse as sp

from ..solvers.coefficients import Scalar, constant
from ..solvers.operator import Field, Remainder, Term

__all__ = ["Block", "BlockBase", "SpringLinks", "LossFactor", "RemainderSum", "check_block"]


@runtime_checkable
class Block(Protocol):
    """What one physics part gives a coupled system (module docstring; one line each)."""

    def fields(self, system) -> list[Field]:
        """Its own unknowns (each a :class:`~skfem_narrowgap.solvers.operator.Field`)."""

    def terms(self, system) -> list[Term]:
        """Its terms of T(omega), each (n, n) on ``system.dofs`` (built after the fields)."""

    def remainder(self, system):
        """Its non-separable part, or None: an object with ``pattern()`` and ``__call__(omega)``,
        both (n, n) sparse."""

    def structure_stiffness(self, system) -> sp.spmatrix | None:
        """Stiffness (N/m) on the structures' free DOFs that joins their vacuum modes, or
        None."""

    def base_vectors(self, system) -> list[tuple[np.ndarray, Scalar]]:
        """Right-hand sides ``(vector (n,), coefficient(omega))`` of a unit base motion (m)."""

    def lowest_frequency(self, system) -> float | None:
        """A lower bound (rad/s) of the natural frequencies of its own unknowns (a lumped
        resonator's ``sqrt(k / m)``), or None: the eigen search starts below it."""

    def reduction(self, red):
        """Its exact elimination onto the vacuum modes of ``red`` (an object with
        ``load(omega) -> (m, m)`` to subtract from T_r and ``start(omega, v)`` -> its
        unknowns of the start vector), or None (then eliminated by sparse LU)."""


class BlockBase:
    """Defaults for a block: no fields, terms, remainder, structure stiffness, base vectors or
    reduction of its own; a block overrides what it brings."""

    def fields(self, system) -> list[Field]:
        return []

    def terms(self, system) -> list[Term]:
        return []

    def remainder(self, system):
        return None

    def structure_stiffness(self, system) -> sp.spmatrix | None:
        return None

    def base_vectors(self, system) -> list[tuple[np.ndarray, Scalar]]:
        return []

    def lowest_frequency(self, system) -> float | None:
        return None

    def reduction(self, red):
        return None


#: the methods of :class:`Block` (:func:`check_block`)
METHODS = ("fields", "terms", "remainder", "structure_stiffness", "base_vectors",
           "lowest_frequency", "reduction")


def check_block(obj, name: str = "block"):
    """``obj`` if it implements :class:`Block`, else a TypeError naming what it lacks."""
    missing = [m for m in METHODS if not callable(getattr(obj, m, None))]
    if missing:
        raise TypeError(f"{name} must be a block (skfem_narrowgap.coupled.blocks.Block: "
                        f"subclass BlockBase and override what it brings), got "
                        f"{type(obj).__name__}, which lacks {', '.join(missing)}")
    return obj


class RemainderSum:
    """The sum of several blocks' non-separable parts (picklable: no closure)."""

    def __init__(self, parts: list) -> None:
        self.parts = parts

    def pattern(self) -> sp.csr_matrix:
        """Every entry the sum can have."""
        return sum((sp.csr_matrix(p.pattern()) for p in self.parts[1:]),
                   sp.csr_matrix(self.parts[0].pattern()))

    def __call__(self, omega: complex) -> sp.csr_matrix:
        return sum((sp.csr_matrix(p(omega)) for p in self.parts[1:]),
                   sp.csr_matrix(self.parts[0](omega)))

    def as_remainder(self) -> Remainder:
        return Remainder(self.pattern(), self)


class SpringLinks(BlockBase):
    """Springs between structures, or from a structure to the base: ``(i, dof_i, k, dof_k,
    stiffness)`` with ``k`` None for the base (N/m; a stack's hold-downs). They join the
    structures' vacuum modes (:meth:`structure_stiffness`) and take the structural loss
    factor with the rest of K."""

    def __init__(self, links: tuple) -> None:
        self.links = tuple(links)

    def structure_stiffness(self, system) -> sp.csr_matrix:
        n = system.n_plate
        rows, cols, vals = [], [], []
        for i, di, k, dk, stiffness in self.links:
            a = system.free_index(i, di)
            b = None if k is None else system.free_index(k, dk)
            pairs = [(a, a, 1.0)] if b is None else [(a, a, 1.0), (b, b, 1.0), (a, b, -1.0),
                                                      (b, a, -1.0)]
            for r, c, sgn in pairs:
                rows.append(r)
                cols.append(c)
                vals.append(sgn * stiffness)
        return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


class LossFactor(BlockBase):
    """Structural damping: the term ``i eta K`` (K: the structures' stiffness with their
    springs and links), so that the stiffness is ``(1 + i eta) K``; eta in [0, 1)."""

    def __init__(self, eta: float) -> None:
        if isinstance(eta, bool) or not isinstance(eta, int | float | np.floating) or \
                not 0 <= eta < 1:
            raise ValueError(f"LossFactor.eta must be a number in [0, 1) (structural damping, "
                             f"K -> (1 + i eta) K), got {eta!r}")
        self.eta = float(eta)

    def terms(self, system) -> list[Term]:
        return [Term("K loss", system.operator_stiffness, constant(1j * self.eta))]
