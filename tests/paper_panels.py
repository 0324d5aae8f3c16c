"""The paper's flexible panel of section 4.4 (eq. 37), built from the package's public API
with the numbers of the paper's data table (``skfem_narrowgap.paper.data.FLEXIBLE_PANEL``).

The plain functions behind the fixtures of ``conftest.py`` (``paper_panel``,
``panel_material``, ``panel_supports``, ``panel_mass``); a module, so that the build functions
of the study tests (``study/study_models.py``), which spawned processes and Dask workers
import by name, build the same panel. The tests of the core layers use these instead of
:mod:`skfem_narrowgap.paper.flexible_panel`; ``paper/test_flexible_panel_fixtures.py`` checks
that both build the same matrices.

The panel: 1.675 m x 1.25 m (half-lengths l_x = 0.8375 m, l_y = 0.625 m, centred at the
origin), rho_p = 1122.2 kg/m^3, E_p = 4.5444e13 Pa, nu_p = 0.3, t_p = 1 mm (2.3496 kg);
simply supported on the short sides x = +-l_x (boundaries ``"left"``, ``"right"``), free on
the long sides; Bogner-Fox-Schmit plate elements. The gap: Q1 elements on the same n x n mesh
(or on its own), P = 0 on the whole perimeter, uniform width h0. SI units.
"""

from __future__ import annotations

from skfem_narrowgap import (
    PAPER_AIR,
    CoupledPanel,
    GapFE,
    Gas,
    Plate,
    PlateMaterial,
    rectangle_mesh,
)
from skfem_narrowgap.paper.data import FLEXIBLE_PANEL

#: Supports of the panel: the short sides x = +-l_x simply supported, the long sides free.
SUPPORTS = {"left": "simply_supported", "right": "simply_supported"}


def material() -> PlateMaterial:
    """The equivalent homogeneous plate of eq. (37) (D in N m, mass per area in kg/m^2)."""
    p = FLEXIBLE_PANEL
    return PlateMaterial.isotropic(p["youngs_modulus"], p["poisson_ratio"], p["thickness"],
                                   p["density"])


def mass() -> float:
    """Mass of the panel, kg: rho_p t_p 2 l_x 2 l_y = 2.3496 kg."""
    p = FLEXIBLE_PANEL
    return p["density"] * p["thickness"] * 4 * p["lx"] * p["ly"]


def panel(h0: float, n_elements: int = 16, *, model: str = "viscothermal",
          gas: Gas = PAPER_AIR, gap_elements: int | None = None) -> CoupledPanel:
    """The coupled panel and gap for a gap width ``h0`` (m): ``n_elements`` x ``n_elements``
    BFS plate elements, Q1 gap elements on the same mesh or, with ``gap_elements``, on a
    mesh of their own; the gap model ``model`` with the gas ``gas`` (the paper's air)."""
    p = FLEXIBLE_PANEL
    mesh = rectangle_mesh(p["lx"], p["ly"], n_elements, n_elements)
    ng = n_elements if gap_elements is None else gap_elements
    gap_mesh = mesh if ng == n_elements else rectangle_mesh(p["lx"], p["ly"], ng, ng)
    gap = GapFE(gap_mesh, h0=h0, gas=gas, model=model, open=("perimeter",))
    return CoupledPanel(Plate(mesh, material()), SUPPORTS, gap)
