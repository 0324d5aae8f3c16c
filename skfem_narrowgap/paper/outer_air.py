r"""Tables I and II with the air outside the gap, six ways beside the measurements.

Not the paper's model (the reproduction's default stays the paper's); six models of the rigid
panels of sections 3.1 and 3.2 (:data:`MODELS`):

* ``"paper"``: the paper's model, the series gap load with ``p = 0`` at the open edges;
* ``"radiation"``: plus the radiation of the panel's outer face into a baffled half space
  (:class:`~skfem_narrowgap.fe.radiation.BaffledRadiation` on a plate mesh of the panel,
  reduced to the rigid mode, :class:`RigidRadiation`);
* ``"radiation_unbaffled"``: instead, the outer face of the panel in free space, without a
  baffle (:class:`FreeRigidRadiation`): half the added mass of the free plate
  (:class:`~skfem_narrowgap.fe.radiation_unbaffled.FreePlate`, incompressible potential
  flow, both faces wetted; each face carries exactly half) and half its dipole (heave) or
  lateral-quadrupole (rotation) radiation resistance;
* ``"end_correction"``: the finite element gap with the open edges lengthened by Veijola's
  elongation ``dl = 0.8488 (1 + 2.676 Kn^0.659) h0``
  (:func:`~skfem_narrowgap.fe.edges.edge_elongation`; a Robin condition
  ``P + dl dP/dn = 0``);
* ``"both"``: the baffled face and the end correction;
* ``"both_unbaffled"``: the unbaffled face and the end correction.

The unbaffled face is a lower bound of the outer air's mass in the narrow-gap limit. By
Thomson's principle (among the divergence-free flows with given normal flux on part of the
boundary, the potential flow has the least kinetic energy) the flow above the plane of the
face with the face's velocity given and no constraint off the face -- the free plate's half
space, ``phi = 0`` off the face -- has the least energy; the real flow, fed through the
gap's open edges, is another such flow and exceeds it by the energy of the difference, which
gathers the flux the free plate sends round its edge into the edge slit: the inertia of the
flow at the open edges, which the end correction models in the viscous regime. The baffled
face (no flux off the face) exceeds the free face by Thomson's principle too but bounds
nothing; it overstates the radiation damping, a monopole's ``(kl)^2`` against the free
face's ``(kl)^4`` (heave) or ``(kl)^6`` (rotation); the real source (the face and the
open edges together move no net volume) is no monopole either and radiates at order
``(kl)^4`` at most.

With the rigid mode ``r`` (``r = 1`` heave, ``r = x`` rotation about the panel's axis
``x = 0``) the plate's radiation load ``(K - omega^2 M + D) U = F`` becomes, for
:class:`~skfem_narrowgap.reference.rigid.RigidPanel` (``D = K - omega^2 m - Z``), the total
air load ``Z(omega) = Z_gap(omega) - r^T D_rad(omega) r``: at low frequency
``- r^T D_rad r = omega^2 m_rad``, the radiation mass (or inertia) adds to the gap's.
SI units, ``exp(i omega t)``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable

import numpy as np

from .._checks import ModelValidityWarning
from ..physics.gas import PAPER_AIR, Gas
from ..physics.narrow_gap import Model
from ..reference.rigid import CriticalDampingError, RigidPanel
from .data import ROTATING_PANEL, TABLE_I, TABLE_II, TRANSLATING_PANEL
from .experiments import fe_gap_load_factory, rotating_panel, translating_panel

__all__ = ["MODELS", "RADIATION_ELEMENTS", "SERIES_TERMS", "END_CORRECTION_GAP",
           "FREE_PLATE_ELEMENTS", "RigidRadiation", "FreeRigidRadiation", "with_radiation",
           "outer_air_table", "outer_air_study"]

#: The six models, in the order of the tables.
MODELS = ("paper", "radiation", "radiation_unbaffled", "end_correction", "both",
          "both_unbaffled")
#: BFS elements per side of the radiating face (the rigid modes' radiation mass to 4e-4
#: (heave) and 2e-3 (rotation) of its converged value, tests/test_outer_air.py).
RADIATION_ELEMENTS = 2
#: Terms of the radiation's power series in omega (beyond the static term).
SERIES_TERMS = 6
#: Graded triangle cells per side of the free plate (two meshes, Richardson-extrapolated
#: as h^2): the square's added-mass coefficient 0.57969, 1.2e-3 above DNV's 0.579 (a
#: three-digit table); the rotating panel's inertia 6.1e-4 above the extrapolation from 16
#: and 24 cells (3.8 s more); the extrapolation changes the finer value by 7e-3 (heave) and
#: 1.4e-2 (rotation) (tests/test_outer_air.py).
FREE_PLATE_ELEMENTS = (12, 16)
#: The finite element gap with the end correction: 8 x 8 biquadratic elements (the phase
#: resonance within 3e-5 of 16 x 16, tests/test_outer_air.py).
END_CORRECTION_GAP = {"n_elements": 8, "element": "Q2"}


def _experiment(kind: str):
    if kind == "translating":
        return TRANSLATING_PANEL
    if kind == "rotating":
        return ROTATING_PANEL
    raise ValueError(f"kind must be 'translating' or 'rotating', got {kind!r}")


class RigidRadiation:
    r"""The baffled radiation of a rigid panel's outer face as a polynomial in omega.

    The plate's :meth:`~skfem_narrowgap.fe.radiation.BaffledRadiation.series_matrices`
    ``A_n`` and coefficients ``f_n(omega)`` are reduced once to the scalars
    ``r^T A_n r``; the load is then
    :math:`L(\omega) = -r^T D(\omega) r = -\sum_n f_n(\omega)\, r^T A_n r`, a polynomial in
    omega, valid at complex omega (the eigenfrequency search).

    Parameters
    ----------
    kind : {"translating", "rotating"}
        The panel of section 3.1 (``r = 1``, load in N/m) or 3.2 (``r = x``, rotation about
        the axis ``x = 0`` parallel to y, load in N m/rad).
    n_elements : int
        BFS elements per side on the panel's face.
    n_terms : int
        Terms of the series beyond the static one.
    gas : Gas
        The outer air (density and speed of sound).
    """

    def __init__(self, kind: str, n_elements: int = RADIATION_ELEMENTS,
                 n_terms: int = SERIES_TERMS, gas: Gas = PAPER_AIR) -> None:
        from ..fe.material import PlateMaterial
        from ..fe.mesh import rectangle_mesh
        from ..fe.plate import Plate
        from ..fe.radiation import BaffledRadiation

        e = _experiment(kind)
        # the radiation depends on the face's geometry and element only, not on the material
        material = PlateMaterial.isotropic(E=7e10, nu=0.3, thickness=1e-3, density=2700.0)
        plate = Plate(rectangle_mesh(e.lx, e.ly, n_elements, n_elements), material)
        dofs = plate.dof_basis.get_dofs(nodes=np.arange(plate.mesh.nvertices)).nodal
        r = np.zeros(plate.ndofs)
        if kind == "translating":
            r[dofs["u"]] = 1.0
        else:  # w = x: the value x at the vertices, the slope w_x = 1
            r[dofs["u"]] = plate.mesh.p[0]
            r[dofs["u_x"]] = 1.0
        self.kind, self.gas, self.n_terms = kind, gas, int(n_terms)
        self.mode = r
        self.radiation = BaffledRadiation(plate, gas)
        mats = self.radiation.series_matrices(self.n_terms)
        coefs = self.radiation.series_coefficients(self.n_terms)
        #: r^T A_n r: the static term (m^3, or m^5 for rotation), then the distance moments
        self.reduced = tuple(float(r @ A @ r) for A in mats)
        #: (power, coefficient) of L(omega) = sum coefficient * omega**power
        self.terms = tuple((c.n, -c.a * s) for c, s in zip(coefs, self.reduced, strict=True))
        #: the face's diameter (m): the largest distance of two of its points
        self.diameter = 2.0 * math.hypot(e.lx, e.ly)

    @property
    def mass(self) -> float:
        """The low-frequency radiation mass ``rho0 r^T S r / (2 pi)``: kg (heave) or kg m^2
        (rotation)."""
        return self.gas.density * self.reduced[0] / (2.0 * math.pi)

    def load(self, omega):
        """``-r^T D(omega) r`` (N/m or N m/rad; ``exp(i omega t)``): the face's air load on
        the panel in the direction of the mode, per unit amplitude, the sign of
        :class:`~skfem_narrowgap.reference.rigid.RigidPanel`'s ``gap_load`` (``omega^2``
        times the radiation mass at low frequency). ``omega`` (rad/s): a number, complex
        allowed, or an array."""
        return sum(a * omega**n for n, a in self.terms)

    def direct_load(self, omega: complex) -> complex:
        """The same from the full matrix :meth:`BaffledRadiation.matrix
        <skfem_narrowgap.fe.radiation.BaffledRadiation.matrix>` (no series), for checks."""
        r = self.mode
        return complex(-(r @ self.radiation.matrix(omega) @ r))

    def truncation_bound(self, omega: complex) -> float:
        r"""Bound on the kernel's truncation error relative to :math:`|e^{-ikr}|`:
        :math:`(|k| D)^{N+1} e^{|\mathrm{Im}\,k| D} / (N+1)!` (Taylor's remainder, D the
        diameter, ``N = n_terms``)."""
        k = complex(omega) / self.gas.speed_of_sound
        x = abs(k) * self.diameter
        return x ** (self.n_terms + 1) / math.factorial(self.n_terms + 1) * math.exp(
            abs(k.imag) * self.diameter)


class FreeRigidRadiation:
    r"""The outer face of a rigid panel in free space (no baffle): a polynomial in omega.

    The plate of the panel (:class:`~skfem_narrowgap.fe.radiation_unbaffled.FreePlate` on
    :func:`~skfem_narrowgap.fe.radiation_unbaffled.graded_rectangle_mesh`, two meshes
    extrapolated) in unbounded air, moving in the rigid mode (``v = 1`` heave, ``v = x``
    rotation about ``x = 0``), has the added mass (or inertia) ``M`` of both faces; the
    potential is odd across the plate, so the outer face carries ``M / 2`` and half the
    radiation resistance, and the inner face's half is replaced by the gap. The load, the sign
    of :class:`RigidRadiation` (``-D``, N/m or N m/rad), is

    .. math::

        L(\omega) = \omega^2 \frac{M}{2} - i\omega \frac{R(\omega)}{2}, \qquad
        R = \frac{\omega^4 M^2}{12\pi\rho_0 c_0^3} \;\text{(heave)}, \quad
        R = \frac{\omega^6 M^2}{60\pi\rho_0 c_0^5} \;\text{(rotation)}

    (:func:`~skfem_narrowgap.fe.radiation_unbaffled.dipole_resistance`, moment ``M/rho_0``;
    :func:`~skfem_narrowgap.fe.radiation_unbaffled.lateral_quadrupole_resistance`), valid at
    complex omega. Neglected: the mass's own change with frequency, relative order
    ``(k l)^2`` (6e-3 at 8.5 Hz for the translating panel).

    Parameters
    ----------
    kind : {"translating", "rotating"}
    n_elements : tuple of two int
        Graded cells per side of the coarse and the fine mesh (fine / coarse = the ratio of
        the extrapolation).
    gas : Gas
    """

    def __init__(self, kind: str, n_elements: tuple[int, int] = FREE_PLATE_ELEMENTS,
                 gas: Gas = PAPER_AIR) -> None:
        from ..fe.radiation_unbaffled import (
            FreePlate,
            dipole_resistance,
            graded_rectangle_mesh,
            lateral_quadrupole_resistance,
            richardson,
        )

        e = _experiment(kind)
        n = tuple(n_elements)
        if len(n) != 2 or not n[0] < n[1]:
            raise ValueError(f"n_elements must be two cell counts, coarse < fine, got "
                             f"{n_elements!r}")

        def mode(x, y):
            return 1.0 + 0.0 * x if kind == "translating" else x

        masses = [FreePlate(graded_rectangle_mesh(e.lx, e.ly, k), gas).added_mass(mode)
                  for k in n]
        self.kind, self.gas, self.n_elements = kind, gas, n
        #: the free plate's added mass or inertia, both faces (kg or kg m^2), extrapolated
        self.free_mass = richardson(*masses, ratio=n[1] / n[0])
        #: relative change of the finer mesh's value by the extrapolation
        self.extrapolation_change = abs(masses[1] / self.free_mass - 1)
        moment = self.free_mass / gas.density
        if kind == "translating":
            power, r1 = 5, dipole_resistance(1.0, moment, gas)  # R = r1 omega^4
        else:
            power, r1 = 7, lateral_quadrupole_resistance(1.0, moment, gas)  # r1 omega^6
        #: (power, coefficient) of L(omega) = sum coefficient * omega**power
        self.terms = ((2, 0.5 * self.free_mass), (power, -0.5j * float(r1)))

    @property
    def mass(self) -> float:
        """The outer face's added mass ``M / 2``: kg (heave) or kg m^2 (rotation)."""
        return 0.5 * self.free_mass

    def resistance(self, omega):
        """The outer face's radiation resistance ``R / 2`` (N s/m or N m s/rad) at ``omega``
        (rad/s)."""
        return -self.load(omega).imag / omega

    def load(self, omega):
        """``L(omega)`` (N/m or N m/rad; ``exp(i omega t)``), the sign of
        :meth:`RigidRadiation.load`; ``omega`` (rad/s) a number, complex allowed, or an
        array."""
        return sum(a * omega**n for n, a in self.terms)


def with_radiation(gap_load: Callable,
                   radiation: RigidRadiation | FreeRigidRadiation | None) -> Callable:
    """``omega -> gap_load(omega) + radiation.load(omega)``: the gap and the outer face
    together (``gap_load`` unchanged if ``radiation`` is None)."""
    if radiation is None:
        return gap_load

    def load(omega):
        return gap_load(omega) + radiation.load(omega)

    return load


def _characteristics(panel: RigidPanel) -> tuple[float, float | None]:
    """Phase resonance (Hz) and the eigenvalue's damping ratio (%, None if overdamped)."""
    f = panel.phase_resonance() / (2 * math.pi)
    try:
        we = panel.eigenfrequency()
    except CriticalDampingError:
        return f, None
    return f, 100 * we.imag / abs(we)


def outer_air_table(kind: str, radiation: RigidRadiation | None = None,
                    paper_rows: list[dict] | None = None, gas: Gas = PAPER_AIR,
                    progress: Callable[[str], None] | None = None,
                    free_radiation: FreeRigidRadiation | None = None) -> list[dict]:
    """Table I (``kind`` "translating") or II ("rotating") six ways (:data:`MODELS`).

    Parameters
    ----------
    kind : {"translating", "rotating"}
    radiation : RigidRadiation, optional
        The outer face's radiation, baffled; default ``RigidRadiation(kind)``.
    paper_rows : list of dict, optional
        The rows of :func:`~skfem_narrowgap.paper.experiments.table1` (or ``table2``): the
        paper model's ``f_phase_hz`` and ``xi_eig_pct`` are taken from them (the same
        functions) instead of computed again.
    gas : Gas
    progress : callable(str), optional
    free_radiation : FreeRigidRadiation, optional
        The outer face without a baffle; default ``FreeRigidRadiation(kind)``.

    Returns
    -------
    list of dict
        Per measured gap: ``h0_mm``, ``f_measured_hz``, ``xi_measured_pct``, the end
        correction ``dl_mm``, and per model m of :data:`MODELS` ``f_<m>_hz`` (phase
        resonance), ``xi_<m>_pct`` (complex eigenvalue; None if overdamped) and
        ``f_<m>_diff_pct`` (against the measured frequency).
    """
    from ..fe.edges import edge_elongation

    _experiment(kind)
    measured = TABLE_I if kind == "translating" else TABLE_II
    make = translating_panel if kind == "translating" else rotating_panel
    rad = RigidRadiation(kind, gas=gas) if radiation is None else radiation
    free = FreeRigidRadiation(kind, gas=gas) if free_radiation is None else free_radiation
    fe = fe_gap_load_factory(kind, gas=gas, end_correction=True, **END_CORRECTION_GAP)
    by_h0 = {r["h0_mm"]: r for r in paper_rows or []}
    rows = []
    for i, (h0_mm, f_meas, xi_meas) in enumerate(measured):
        if progress:
            progress(f"{kind} panel with the outer air: h0 = {h0_mm} mm "
                     f"({i + 1}/{len(measured)})")
        h0 = h0_mm * 1e-3
        row = {"h0_mm": float(h0_mm), "f_measured_hz": f_meas, "xi_measured_pct": xi_meas,
               "dl_mm": 1e3 * edge_elongation(h0, gas)}
        with warnings.catch_warnings():  # the table's rows list the validity warnings
            warnings.simplefilter("ignore", ModelValidityWarning)
            panel = make(h0, Model.VISCOTHERMAL, gas)
            lengthened = fe(h0, Model.VISCOTHERMAL)
        series = panel.gap_load
        loads = {"radiation": with_radiation(series, rad),
                 "radiation_unbaffled": with_radiation(series, free),
                 "end_correction": lengthened,
                 "both": with_radiation(lengthened, rad),
                 "both_unbaffled": with_radiation(lengthened, free)}
        if float(h0_mm) in by_h0:
            p = by_h0[float(h0_mm)]
            results = {"paper": (p["f_phase_hz"], p["xi_eig_pct"])}
        else:
            loads = {"paper": series, **loads}
            results = {}
        for m, load in loads.items():
            results[m] = _characteristics(RigidPanel(panel.mass, panel.stiffness, load))
        for m in MODELS:
            f, xi = results[m]
            row[f"f_{m}_hz"], row[f"xi_{m}_pct"] = f, xi
            row[f"f_{m}_diff_pct"] = 100 * (f - f_meas) / f_meas
        rows.append(row)
    return rows


def outer_air_study(paper_tables: dict | None = None, gas: Gas = PAPER_AIR,
                    progress: Callable[[str], None] | None = None) -> dict:
    """Tables I and II six ways (:func:`outer_air_table`) with the radiation's data.

    Parameters
    ----------
    paper_tables : dict, optional
        ``{"table1": rows, "table2": rows}`` of the paper's model (see
        :func:`outer_air_table`'s ``paper_rows``).
    gas : Gas
    progress : callable(str), optional

    Returns
    -------
    dict
        ``table1`` and ``table2`` (rows of :func:`outer_air_table`); ``radiation``: per
        panel the baffled face's radiation mass (kg or kg m^2), the mesh and series sizes,
        and the series' truncation, measured against the full matrix and bounded, at the
        highest measured frequency of the table (the largest k D); ``radiation_unbaffled``:
        per panel the free face's mass (half the free plate's ``free_plate_mass``), the
        meshes and the extrapolation's change, the added-mass coefficient
        ``M / (rho pi a^2 b / 4)`` (heave, a <= b the sides) and, at the same frequency, the
        free face's radiation resistance over the baffled face's.
    """
    paper_tables = paper_tables or {}
    out: dict = {"radiation": {}, "radiation_unbaffled": {}}
    for key, kind, measured in (("table1", "translating", TABLE_I),
                                ("table2", "rotating", TABLE_II)):
        e = _experiment(kind)
        rad = RigidRadiation(kind, gas=gas)
        free = FreeRigidRadiation(kind, gas=gas)
        omega = 2 * math.pi * max(f for _, f, _ in measured)
        series, direct = complex(rad.load(omega)), rad.direct_load(omega)
        unit = "kg" if kind == "translating" else "kg m^2"
        out["radiation"][kind] = {
            "radiation_mass": rad.mass,
            "unit": unit,
            "n_elements": RADIATION_ELEMENTS, "n_terms": rad.n_terms,
            "k_diameter": omega / gas.speed_of_sound * rad.diameter,
            "series_error": abs(series - direct) / abs(direct),
            "series_bound": rad.truncation_bound(omega),
        }
        a, b = sorted((2 * e.lx, 2 * e.ly))
        out["radiation_unbaffled"][kind] = {
            "radiation_mass": free.mass, "free_plate_mass": free.free_mass, "unit": unit,
            "n_elements": list(free.n_elements),
            "extrapolation_change": free.extrapolation_change,
            "added_mass_coefficient": (free.free_mass / (gas.density * math.pi * a * a * b / 4)
                                       if kind == "translating" else None),
            "resistance_ratio": float(free.resistance(omega) / (-series.imag / omega)),
        }
        out[key] = outer_air_table(kind, rad, paper_tables.get(key), gas, progress, free)
    return out
