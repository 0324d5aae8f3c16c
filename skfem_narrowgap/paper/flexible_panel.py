"""The flexible solar panel of section 4.4: first coupled mode against the gap width
(figures 11-13) and the generalized added masses quoted in the text.

The panel (eq. 37): 1.675 m x 1.25 m (half-lengths l_x = 0.8375 m, l_y = 0.625 m, centred at
the origin), rho_p = 1122.2 kg/m^3, E_p = 4.5444e13 Pa, nu_p = 0.3, t_p = 1 mm (panel mass
2.3496 kg); simply supported on the short sides x = +-l_x (boundaries ``"left"``,
``"right"``), free on the long sides. The gap: the paper's air (eq. 21), open edges (P = 0
on the whole perimeter), uniform width h0. Plate: Bogner-Fox-Schmit elements; gap: Q1
elements on the same n x n mesh (the paper: 16 x 16 shells and 16 x 16 four-noded acoustic
elements). Time dependence ``exp(i omega t)``.

Definitions (:mod:`skfem_narrowgap.coupled.modes`): ``f1 = |omega_1| / 2 pi``, ``xi = Im omega_1 /
|omega_1|``, shear wave number ``s = h0 sqrt(rho0 |omega_1| / mu)`` at the eigenfrequency,
generalized added mass ``m_a = m_gen (omega_vac^2 / |omega_1|^2 - 1)`` with the mode at unit
mean-square displacement (``m_gen`` = panel mass). The inviscid calculation is the paper's
"modified wave equation": B = 1, n = gamma (model ``"inviscid"``).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable

import numpy as np

from ..coupled.modes import coupled_modes
from ..coupled.modes_result import OverdampedModeError
from ..coupled.panel import CoupledPanel
from ..fe.gap.gap_fe import GapFE
from ..fe.meshes.rectangle import rectangle_mesh
from ..fe.plates.kirchhoff import Plate
from ..fe.plates.material import PlateMaterial
from ..fe.plates.vacuum import vacuum_modes
from ..physics.gas import PAPER_AIR, Gas, air
from ..physics.narrow_gap import Model
from .data import FLEXIBLE_PANEL, QUOTED

__all__ = [
    "PANEL_BCS",
    "panel_material",
    "panel_mass",
    "panel_system",
    "first_mode",
    "flexible_panel_sweep",
    "mesh_refinement",
    "launch_ascent",
    "LAUNCH_PRESSURES_PA",
    "QUOTED_ADDED_MASS_KG",
]

#: Supports of the panel: the short sides x = +-l_x simply supported, the long sides free.
PANEL_BCS = {"left": "simply_supported", "right": "simply_supported"}

#: Ambient pressures of :func:`launch_ascent`, Pa: the pad, about 16 km, 40 km and 48 km.
LAUNCH_PRESSURES_PA = (101325.0, 10000.0, 300.0, 100.0)

#: The paper's generalized added masses of the first mode, kg, by gap width in mm.
QUOTED_ADDED_MASS_KG = {10: QUOTED["flexible_added_mass_10mm_kg"],
                        3: QUOTED["flexible_added_mass_3mm_kg"]}


def panel_material() -> PlateMaterial:
    """The equivalent homogeneous plate of eq. (37) (D in N m, mass per area in kg/m^2)."""
    p = FLEXIBLE_PANEL
    return PlateMaterial.isotropic(p["youngs_modulus"], p["poisson_ratio"], p["thickness"],
                                   p["density"])


def panel_mass() -> float:
    """Mass of the panel, kg: rho_p t_p 2 l_x 2 l_y = 2.3496 kg."""
    p = FLEXIBLE_PANEL
    return p["density"] * p["thickness"] * 4 * p["lx"] * p["ly"]


def _check_n(name: str, n) -> int:
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise ValueError(f"{name} must be an integer >= 2 (elements per side), got {n!r}")
    return n


def panel_system(h0: float, n_elements: int = 16, *, model: Model | str = "viscothermal",
                 gas: Gas = PAPER_AIR, gap_elements: int | None = None) -> CoupledPanel:
    """The coupled panel and gap of section 4.4 for a gap width ``h0`` (m).

    Parameters
    ----------
    h0 : float
        Gap width, m, > 0.
    n_elements : int
        Plate elements per side (BFS), >= 2.
    model : Model or str
        Gap model option (:class:`~skfem_narrowgap.physics.narrow_gap.Model`).
    gas : Gas
        The gas; default the paper's air (eq. 21).
    gap_elements : int, optional
        Q1 gap elements per side; default ``n_elements`` (matching meshes). Otherwise a
        separate gap mesh, coupled through the plate basis evaluated on it.
    """
    n = _check_n("n_elements", n_elements)
    ng = n if gap_elements is None else _check_n("gap_elements", gap_elements)
    p = FLEXIBLE_PANEL
    mesh = rectangle_mesh(p["lx"], p["ly"], n, n)
    gap_mesh = mesh if ng == n else rectangle_mesh(p["lx"], p["ly"], ng, ng)
    plate = Plate(mesh, panel_material())
    gap = GapFE(gap_mesh, h0=h0, gas=gas, model=model, open=("perimeter",))
    return CoupledPanel(plate, PANEL_BCS, gap)


def first_mode(system: CoupledPanel) -> dict:
    """First coupled mode of ``system`` as a row: ``f1_hz``, ``f1_damped_hz``, ``xi_pct``,
    ``shear_wave_number``, ``added_mass_kg``, ``f_vacuum_hz``, ``residual``.

    The first mode is the oscillatory root whose plate motion is mostly the fundamental
    vacuum mode (the lowest root, unless that mode is overdamped and a higher one is lower).

    Raises
    ------
    OverdampedModeError
        None of the lowest four roots is the fundamental: it is overdamped (damping ratio
        above ``sin(eigen.THETA_MAX)``, no oscillatory eigenvalue).
    """
    for n in (1, 4):
        m = coupled_modes(system, n)
        hits = np.nonzero(m.vacuum_mode == 0)[0]
        if hits.size:
            j = int(hits[0])
            break
    else:
        f_vac1 = float(vacuum_modes(system.plates[0], system.fixed[0], 1)[0][0])
        raise OverdampedModeError(
            f"the fundamental mode ({f_vac1:.5g} Hz in vacuum) is overdamped: none of the "
            f"four lowest oscillatory roots "
            f"({', '.join(f'{f:.4g}' for f in m.frequency_hz)} Hz) has its shape, so it has "
            "no oscillatory eigenvalue")
    m = m.select([j])
    return {
        "f1_hz": float(m.frequency_hz[0]),
        "f1_damped_hz": float(m.damped_frequency_hz[0]),
        "xi_pct": float(100 * m.damping_ratio[0]),
        "shear_wave_number": float(m.shear_wave_number[0]),
        "added_mass_kg": float(m.added_mass[0]),
        "f_vacuum_hz": float(m.vacuum_frequency_hz[0]),
        "residual": float(m.residual[0]),
        "omega": complex(m.omega[0]),
    }


def flexible_panel_sweep(gaps_mm: Iterable[float] = FLEXIBLE_PANEL["gaps_mm"],
                         n_elements: int = 16,
                         progress: Callable[[str], None] | None = None,
                         model: Model | str = "viscothermal") -> list[dict]:
    """First eigenfrequency, damping and added mass of the panel against the gap width.

    Figures 11 (f1 viscous and inviscid), 12 (damping) and 13 (shear wave number at the
    eigenfrequency); the added masses quoted in the text.

    Parameters
    ----------
    gaps_mm : iterable of float
        Gap widths in mm (> 0); default the paper's 2 ... 50 mm.
    n_elements : int
        Elements per side for plate and gap (16 in the paper).
    progress : callable(str), optional
        Called with a message after each gap width.
    model : Model or str
        The "viscous" model (default viscothermal); the inviscid one is always B = 1,
        n = gamma.

    Returns
    -------
    list of dict
        Per gap width: ``h0_mm``; ``f1_hz`` = ``|omega_1| / 2 pi`` (Hz), ``f1_damped_hz`` =
        ``Re omega_1 / 2 pi``, ``xi_pct`` (damping ratio, %), ``shear_wave_number`` (at 2 pi f1),
        ``added_mass_kg`` (generalized, unit mean-square mode), ``f1_inviscid_hz`` and
        ``added_mass_inviscid_kg`` (inviscid model), ``f_vacuum_hz`` (Hz),
        ``quoted_added_mass_kg`` (the paper's value at 3 and 10 mm, else None), and
        ``seconds`` (wall time of the row).
    """
    gaps = [float(g) for g in gaps_mm]
    if not gaps or any(not g > 0 for g in gaps):
        raise ValueError(f"gaps_mm must be gap widths > 0 mm, got {gaps_mm!r}")
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be a callable(str) or None, got {progress!r}")
    base = panel_system(gaps[0] * 1e-3, n_elements, model=model)
    rows = []
    for g in gaps:
        t0 = time.perf_counter()
        visc = first_mode(base.with_gap_parameters(h0=g * 1e-3, model=model))
        inv = first_mode(base.with_gap_parameters(h0=g * 1e-3, model=Model.INVISCID))
        row = {"h0_mm": g, **{k: v for k, v in visc.items() if k not in ("omega",)},
               "f1_inviscid_hz": inv["f1_hz"], "added_mass_inviscid_kg": inv["added_mass_kg"],
               "quoted_added_mass_kg": QUOTED_ADDED_MASS_KG.get(int(g) if g == int(g)
                                                                else None),
               "seconds": time.perf_counter() - t0}
        rows.append(row)
        if progress is not None:
            progress(f"flexible panel h0 = {g:g} mm: f1 = {row['f1_hz']:.4f} Hz, xi = "
                     f"{row['xi_pct']:.3f} %, m_a = {row['added_mass_kg']:.2f} kg")
    return rows


def mesh_refinement(gaps_mm: Iterable[float] = (3, 10),
                    n_elements: Iterable[int] = (8, 16, 32)) -> list[dict]:
    """First mode on refined meshes (plate and gap n x n), for the convergence check.

    Returns
    -------
    list of dict
        Per (gap width, mesh): ``h0_mm``, ``n_elements``, ``n_dofs`` (unknowns of T),
        ``f1_hz``, ``xi_pct``, ``added_mass_kg``, ``f_vacuum_hz``, ``seconds``.
    """
    gaps = [float(g) for g in gaps_mm]
    ns = [_check_n("n_elements", n) for n in n_elements]
    rows = []
    for n in ns:
        base = panel_system(gaps[0] * 1e-3, n)
        for g in gaps:
            t0 = time.perf_counter()
            s = base.with_gap_parameters(h0=g * 1e-3)
            r = first_mode(s)
            rows.append({"h0_mm": g, "n_elements": n, "n_dofs": s.n, "f1_hz": r["f1_hz"],
                         "xi_pct": r["xi_pct"], "added_mass_kg": r["added_mass_kg"],
                         "f_vacuum_hz": r["f_vacuum_hz"],
                         "seconds": time.perf_counter() - t0})
    return rows


def launch_ascent(pressures_pa: Iterable[float] = LAUNCH_PRESSURES_PA, h0_mm: float = 3.0,
                  n_elements: int = 16, temperature: float = 288.15) -> list[dict]:
    """First coupled mode of the panel as the ambient pressure falls, without and with slip.

    The gap's air at each pressure is :func:`~skfem_narrowgap.physics.gas.air` at
    ``temperature`` (the gaps vent: their pressure follows the ambient one); the mode is
    computed with the no-slip viscothermal model and with first-order wall slip
    (``rarefaction="slip"``, full accommodation; valid to Kn of about 0.1). Time dependence
    ``exp(i omega t)``.

    Parameters
    ----------
    pressures_pa : iterable of float
        Ambient pressures, Pa, > 0.
    h0_mm : float
        Gap width, mm, > 0.
    n_elements : int
        Elements per side, plate and gap (>= 2).
    temperature : float
        Gas temperature, K, > 0.

    Returns
    -------
    list of dict
        Per pressure: ``p0_pa``, ``h0_mm``, ``knudsen`` (mean free path / h0), ``f1_hz``,
        ``xi_pct``, ``added_mass_kg`` (no slip), ``f1_slip_hz``, ``xi_slip_pct``,
        ``added_mass_slip_kg`` (with slip); definitions as in :func:`first_mode`.

    Raises
    ------
    OverdampedModeError
        The fundamental is overdamped at one of the pressures (at 3 mm: about 2.5-4 kPa).
    """
    ps = [float(p) for p in pressures_pa]
    if not ps or any(not p > 0 for p in ps):
        raise ValueError(f"pressures_pa must be pressures > 0 Pa, got {pressures_pa!r}")
    if not float(h0_mm) > 0:
        raise ValueError(f"h0_mm must be a gap width > 0 mm, got {h0_mm!r}")
    h0 = float(h0_mm) * 1e-3
    base = panel_system(h0, n_elements, gas=air(ps[0], temperature))
    rows = []
    for p in ps:
        gas = air(p, temperature)
        plain = first_mode(base.with_gap_parameters(gas=gas, rarefaction=None))
        slip = first_mode(base.with_gap_parameters(gas=gas, rarefaction="slip"))
        rows.append({"p0_pa": p, "h0_mm": float(h0_mm),
                     "knudsen": gas.mean_free_path() / h0,
                     "f1_hz": plain["f1_hz"], "xi_pct": plain["xi_pct"],
                     "added_mass_kg": plain["added_mass_kg"],
                     "f1_slip_hz": slip["f1_hz"], "xi_slip_pct": slip["xi_pct"],
                     "added_mass_slip_kg": slip["added_mass_kg"]})
    return rows
