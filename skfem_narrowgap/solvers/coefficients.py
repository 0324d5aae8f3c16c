r"""The scalar functions of a split operator :math:`T(\omega) = \sum_k f_k(\omega) A_k`:
constants, the mass matrix's :math:`-\omega^2`, and when two terms have the same one.

A coefficient is any callable ``f(omega) -> complex`` (omega in rad/s, complex in eigenvalue
searches; ``exp(i omega t)``), picklable for studies on several processes. Two terms whose
coefficients compare equal (``==``) are the same function of omega, and a solver may add
their matrices once instead of carrying both (a reduced model's products, residuals and
Taylor moments then cost a term instead of two; the three equal gaps of a stowed wing give
two gap terms instead of six). A model that builds coefficients as objects says when they
are equal (e.g. :class:`~skfem_narrowgap.coupled.gap_block.GapScalar`: the same scalar of
the same gap physics); plain functions and bound methods are equal only to themselves, so
nothing is merged that is not known to be the same.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import scipy.sparse as sp

__all__ = ["constant", "is_constant", "minus_omega_squared", "merge_terms"]

Scalar = Callable[[complex], complex]


def constant(value: complex = 1.0) -> Scalar:
    """The coefficient ``f(omega) = value``, picklable (no lambda)."""
    return _Constant(complex(value))


def is_constant(coefficient) -> bool:
    """True for a coefficient made by :func:`constant` (independent of omega)."""
    return isinstance(coefficient, _Constant)


@dataclass(frozen=True)
class _Constant:
    value: complex

    def __call__(self, omega: complex) -> complex:
        return self.value

    def derivative(self, omega: complex) -> complex:
        return 0.0


class _MinusOmegaSquared:
    """The coefficient of a mass matrix, ``f(omega) = -omega^2`` (rad^2/s^2)."""

    def __call__(self, omega: complex) -> complex:
        return -omega * omega

    def derivative(self, omega: complex) -> complex:
        return -2.0 * omega

    def __reduce__(self):
        return "minus_omega_squared"  # pickles as the module's one instance


#: The coefficient of a mass matrix, ``f(omega) = -omega^2`` (rad^2/s^2).
minus_omega_squared = _MinusOmegaSquared()


def merge_terms(coefficients: Sequence[Scalar], matrices: Sequence[sp.spmatrix]
                ) -> tuple[list[Scalar], list[sp.spmatrix]]:
    r"""The same operator :math:`\sum_k f_k A_k` with fewer terms: every constant term folded
    into one, :math:`(\sum_k c_k A_k)` with coefficient 1, and the terms of equal
    coefficients (``==``) summed, in the order of their first appearance.

    Parameters
    ----------
    coefficients : sequence of callable
        ``f_k(omega)``.
    matrices : sequence of scipy.sparse matrix
        ``A_k``, one shape.

    Returns
    -------
    coefficients, matrices : list
        The merged terms (the constant one first, if any). Exact: the sums are of the
        matrices' entries, with no function evaluated.
    """
    if len(coefficients) != len(matrices):
        raise ValueError(f"coefficients and matrices must pair up, got {len(coefficients)} "
                         f"and {len(matrices)}")
    out_f: list[Scalar] = []
    out_A: list[sp.spmatrix] = []
    constant_sum = None
    for f, A in zip(coefficients, matrices, strict=True):
        if is_constant(f):
            part = A * f.value if f.value != 1 else A
            constant_sum = part if constant_sum is None else constant_sum + part
            continue
        for k, g in enumerate(out_f):
            if g == f:
                out_A[k] = out_A[k] + A
                break
        else:
            out_f.append(f)
            out_A.append(A)
    if constant_sum is not None:
        out_f.insert(0, constant(1.0))
        out_A.insert(0, constant_sum)
    return out_f, out_A
