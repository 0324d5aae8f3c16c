"""The reduced models kept between sweeps (matrices only): :class:`ReducedModel` holds the
basis of one operator, right-hand side and set of outputs (or one per band of frequencies)
for the next :func:`~skfem_narrowgap.solvers.rom.reduced_sweep`, and recognises when a sweep
asks for another problem. ``exp(i omega t)``, omega in rad/s.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

from .operator import SplitOperator, SplitVector
from .reduced_basis import ReducedBasis, evaluate

__all__ = ["ReducedModel"]


#: Angular frequencies (rad/s) at which two right-hand sides' coefficients are compared.
_PROBE_OMEGA = (1.0, 37.0, 1234.5)


def _same_rhs(a: SplitVector, b: SplitVector) -> bool:
    return (len(a.vectors) == len(b.vectors)
            and all(np.array_equal(x, y) for x, y in zip(a.vectors, b.vectors, strict=True))
            and all(np.allclose(evaluate(f, np.array(_PROBE_OMEGA)),
                                evaluate(g, np.array(_PROBE_OMEGA)), rtol=1e-14, atol=0)
                    for f, g in zip(a.coefficients, b.coefficients, strict=True)))


def _same_outputs(a: sp.spmatrix | None, b: sp.spmatrix | None) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return a.shape == b.shape and (a != b).nnz == 0


class ReducedModel:
    """The reduced model of one operator, right-hand side and set of outputs, kept between
    sweeps: pass the same object to every :func:`reduced_sweep` of a sequence (e.g. the
    batches of an adaptive frequency sampling), and each sweep starts from the basis the
    earlier ones built, adding expansion points only where its frequencies need them.

    A sweep with another operator, right-hand side or outputs starts a new basis in it (the
    object is a cache: it never changes a result beyond the tolerance).

    Parameters
    ----------
    octaves : float, optional
        Keep one basis per band of this many octaves (bands ``[2^(k b), 2^((k + 1) b))`` Hz,
        b = ``octaves``) instead of one for every frequency: each frequency is then solved on
        its band's basis alone. A wide band with many resonances (a launch spectrum's
        20-2000 Hz) needs many expansion points; on one basis each frequency costs
        ``r^3`` with r the size of all of them, on local ones the size of its band's. The
        factorizations are about the same (each resonance needs a point near it either
        way). Default None: one basis.
    roundoff : bool
        Estimate the condition of each expansion point's factorization (Hager-Higham, a
        few solves a point) for the sweeps' ``roundoff``; False leaves it NaN (an analysis
        that does not report it: a launch random response, where it was 8 % of the time).

    Attributes
    ----------
    basis : ReducedBasis or None
        The basis so far (one band, ``octaves`` None).
    factorizations : int
        Expansion points added over all sweeps (and bands).
    band_models : dict of int to ReducedModel
        With ``octaves``: the model of band k (``[2^(k b), 2^((k + 1) b))`` Hz), once a
        sweep had frequencies in it.
    """

    def __init__(self, octaves: float | None = None, roundoff: bool = True) -> None:
        if not isinstance(roundoff, bool):
            raise ValueError(f"roundoff must be True or False, got {roundoff!r}")
        self.roundoff = roundoff
        if octaves is not None and (isinstance(octaves, bool)
                                    or not isinstance(octaves, int | float)
                                    or not 0.05 <= octaves <= 64):
            raise ValueError(f"octaves must be None or a number of octaves in [0.05, 64], "
                             f"got {octaves!r}")
        self.octaves = None if octaves is None else float(octaves)
        self.basis: ReducedBasis | None = None
        self.outputs: sp.spmatrix | None = None
        self.factorizations = 0
        self.band_models: dict[int, ReducedModel] = {}

    def bands(self, omega: np.ndarray) -> list[tuple[np.ndarray, ReducedModel]]:
        """``(indices, model)`` of the frequencies ``omega`` (rad/s) of each band, with the
        model of its basis: ``[(all, self)]`` for one basis."""
        if self.octaves is None:
            return [(np.arange(omega.size), self)]
        key = np.floor(np.log2(omega / (2 * math.pi)) / self.octaves).astype(int)
        return [(np.flatnonzero(key == k),
                 self.band_models.setdefault(int(k), ReducedModel(roundoff=self.roundoff)))
                for k in np.unique(key)]

    def basis_for(self, operator: SplitOperator, rhs: SplitVector, L: sp.spmatrix | None,
                  make) -> ReducedBasis:
        """The kept basis if it was built for ``operator``, ``rhs`` and outputs ``L``, else a
        new one from ``make()``."""
        b = self.basis
        if b is None or b.operator is not operator or not _same_rhs(b.rhs, rhs) \
                or not _same_outputs(self.outputs, L):
            self.basis, self.outputs = make(), L
        return self.basis

    def restart(self, make) -> ReducedBasis:
        """Replace the kept basis by ``make()`` (same operator, right-hand side and outputs)."""
        self.basis = make()
        return self.basis
