"""Edges of a gap: which are open, closed or lengthened (end correction), by boundary name.

* open (``P = 0``, the paper's case): Dirichlet, the open DOFs are eliminated;
* closed (``dP/dn = 0``, a wall): natural; every boundary facet not named is closed;
* open with an end correction (``P + dl dP/dn = 0``): a Robin term, ``dl`` in m or
  ``"veijola"`` (:func:`edge_elongation`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import skfem

from ..._checks import check_positive
from ...physics.gas import PAPER_AIR, Gas
from ..meshes.parts import require_boundaries

__all__ = ["VEIJOLA", "edge_elongation", "EdgeSet", "classify_edges"]

#: ``end_correction`` value selecting the elongation of :func:`edge_elongation`.
VEIJOLA = "veijola"

# Veijola, Pursula, Raback, J. Micromech. Microeng. 15 (2005) 1624: dl = 0.8488 (1 +
# 2.676 Kn^0.659) h0. The same constants are in Elmer's ReynoldsSolver ("Open Side"
# boundary condition, P. Raback), the Robin term h^3/(12 mu dl) of the Reynolds equation.
_DL_CONTINUUM = 0.8488
_DL_KN_FACTOR = 2.676
_DL_KN_POWER = 0.659


def edge_elongation(h0, gas: Gas = PAPER_AIR):
    """Equivalent elongation dl of a gap beyond an open edge (end correction), m.

    ``dl = 0.8488 (1 + 2.676 Kn^0.659) h0`` with the Knudsen number ``Kn = l / h0``
    (``l``: :meth:`Gas.mean_free_path`): the approximate design formula of Veijola, Pursula
    and Raback, "Extending the validity of squeezed-film damper models with elongations of
    surface dimensions", J. Micromech. Microeng. 15 (2005) 1624, for the open-end elongation
    of a squeezed-film gap, continuum to rarefied flow.

    Parameters
    ----------
    h0 : float or array_like
        Gap width at the edge, m, > 0.
    gas : Gas
        The gas (for the mean free path).

    Returns
    -------
    float or ndarray
        dl, m. For air at 1 atm and h0 = 1 mm, dl = 0.85 mm.

    Notes
    -----
    The formula was derived for the viscous (Reynolds) regime, s << 1; at large shear wave
    numbers the end correction of the inertial flow differs and dl is an estimate.
    """
    check_positive("h0", h0, "m")
    h0 = np.asarray(h0, dtype=float)
    kn = gas.mean_free_path() / h0
    out = _DL_CONTINUUM * (1.0 + _DL_KN_FACTOR * kn**_DL_KN_POWER) * h0
    return float(out) if out.ndim == 0 else out


def _names(label: str, value) -> tuple[str, ...]:
    if value is None:
        return ()
    names = (value,) if isinstance(value, str) else tuple(value)
    for n in names:
        if not isinstance(n, str):
            raise TypeError(f"{label} must list boundary names (str), got {value!r}")
    return names



@dataclass(frozen=True)
class EdgeSet:
    """The named edges of a gap and the pressure DOFs they fix."""

    open: tuple[str, ...]
    closed: tuple[str, ...]
    end_correction: dict
    open_dofs: np.ndarray
    free_dofs: np.ndarray


def classify_edges(mesh: skfem.Mesh, basis: skfem.CellBasis, open_, closed, end_correction,
                   h0: float | None, gas: Gas) -> EdgeSet:
    """Check the named open, closed and lengthened edges of ``mesh`` and return them with the
    open (eliminated) and free pressure DOFs of ``basis``. ``h0``: the uniform gap width (m),
    or None for a varying gap (a Veijola elongation is then evaluated locally)."""
    if not isinstance(end_correction, Mapping):
        raise TypeError(f"end_correction must map boundary names to dl (m) or "
                        f"'{VEIJOLA}', got {end_correction!r}")
    kinds = {"open": _names("open", open_), "closed": _names("closed", closed),
             "end_correction": _names("end_correction", end_correction.keys())}
    seen: dict[str, str] = {}
    for kind, names in kinds.items():
        for n in names:
            if n in seen:
                raise ValueError(f"boundary {n!r} is named twice ({seen[n]} and {kind})")
            seen[n] = kind
    require_boundaries(mesh, list(seen))
    on_boundary = set(mesh.boundary_facets().tolist())
    owner: dict[int, str] = {}
    for n, kind in seen.items():
        facets = np.asarray(mesh.boundaries[n])
        if not on_boundary.issuperset(facets.tolist()):
            raise ValueError(f"boundary {n!r} ({kind}) has facets inside the mesh; open, "
                             "closed and lengthened edges must lie on its boundary")
        for f in facets.tolist():
            if f in owner and seen[owner[f]] != kind:
                raise ValueError(f"boundaries {owner[f]!r} ({seen[owner[f]]}) and {n!r} "
                                 f"({kind}) share facet {f}: an edge is open, closed or "
                                 "lengthened, not two of these (the default is "
                                 "open=('perimeter',): name the open edges explicitly)")
            owner[f] = n
    corrections: dict[str, float | str] = {}
    for n, dl in end_correction.items():
        if isinstance(dl, str):
            if dl.lower() != VEIJOLA:
                raise ValueError(f"end_correction[{n!r}] must be dl in m (> 0) or "
                                 f"'{VEIJOLA}', got {dl!r}")
            dl = VEIJOLA if h0 is None else edge_elongation(h0, gas)
        else:
            check_positive(f"end_correction[{n!r}] (dl)", dl, "m")
            dl = float(dl)
        corrections[n] = dl
    if kinds["open"]:
        facets = np.unique(np.concatenate(
            [np.asarray(mesh.boundaries[n]) for n in kinds["open"]]))
        open_dofs = np.unique(basis.get_dofs(facets=facets).all())
    else:
        open_dofs = np.zeros(0, dtype=np.int64)
    return EdgeSet(kinds["open"], kinds["closed"], corrections, open_dofs,
                   basis.complement_dofs(open_dofs))
