r"""A closed volume of gas as a block: one uniform pressure, its compliance, the faces of
structures that displace it and the gap edges that open into it.

Time dependence ``exp(i omega t)``, SI units. A cavity of volume :math:`V` (m^3) small
against the wavelength (:math:`\omega V^{1/3} / c_0 \ll 1`: the pressure :math:`p_c` is
uniform) whose gas is compressed by the motion of its walls and by the flow :math:`U_{in}`
(m^3/s) that enters it. Conservation of mass with the polytropic relation
:math:`\delta\rho / \rho_0 = p_c / (n p_0)` gives

.. math:: \frac{V}{n p_0}\, i\omega p_c = U_{in} - i\omega\, \delta V, \qquad
          \delta V = \sum_{faces} \sigma \int q\, w \, dA ,

:math:`\delta V` the volume the faces add to the cavity (:math:`\sigma = +1` when the face's
+w enlarges it, -1 when it shrinks it; :math:`q(x, y)` the part of the face over the
cavity, 1 by default). Divided by :math:`-i\omega` this is the cavity's row,

.. math:: -C\, p_c - \sigma c^T w + \frac{U_{in}}{i\omega} = 0, \qquad C = \frac{V}{n p_0}
          \;(\mathrm{m^3/Pa}), \quad c = \int q \phi \, dA ,

the same form as a gap's row :math:`G P - \hat C w - U_{out} / (i\omega) = 0` (whose
:math:`g_M M_a = -h_0 / (n p_0) M_a` is its compliance). The face's force on the structure is
:math:`+\sigma c\, p_c`, on the left :math:`-\sigma c\, p_c`: the coupling is symmetric.

Polytropic constant (``model``): ``"adiabatic"`` :math:`n = \gamma`, ``"isothermal"`` n = 1,
``"viscothermal"`` the :math:`n(s\sigma)` of a slab of gas between two isothermal walls (the
slit of the narrow-gap model, eq. 9) at the hydraulic width :math:`d = 2V/S` (S the wetted
surface, m^2): exact for a slab (edges neglected, :math:`d = 2V/S` is its thickness), and for
any shape the right low-frequency limit (n -> 1: the whole gas isothermal) and the right
high-frequency asymptote, whose correction of the compliance is the thermal boundary layer's
:math:`(\gamma - 1)\,\delta_t (1 - i) S / (2 V)` per unit compliance for any smooth wall
(:math:`\delta_t = \sqrt{2 \kappa / (\rho_0 c_p \omega)}`); in between the shape matters
(docs/theory/holes_and_cavities.rst).

A gap edge opening straight into the cavity (``edges``: a lumped edge of a gap,
``GapFE(..., lumped=...)``): the cavity's pressure is that edge's pressure, so the cavity has
no unknown of its own; its terms go on the edge's row, and :math:`U_{in}` is then the gap's
outflow across the edge. :meth:`Cavity.pressure_index` is the contract other blocks use to
connect to it (:class:`~skfem_narrowgap.coupled.holes.HoleChannel`, a perforation).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Sequence

import numpy as np
import scipy.sparse as sp

from .._checks import check_positive, warn_validity
from ..physics.gas import PAPER_AIR, Gas, check_gas
from ..physics.narrow_gap import gap_coefficients
from ..solvers.coefficients import constant
from ..solvers.operator import Field, Term
from .blocks import BlockBase
from .gap_block import rows_shared

__all__ = ["Cavity", "CavityReduction", "CAVITY_MODELS", "cavity_polytropic_constant",
           "LUMPED_CAVITY_LIMIT"]

#: the polytropic models of a cavity
CAVITY_MODELS = ("adiabatic", "isothermal", "viscothermal")

#: ``omega V^(1/3) / c0`` above which the cavity's pressure is no longer uniform (its first
#: acoustic mode, at ``k L = pi`` for a length L, is near)
LUMPED_CAVITY_LIMIT = 0.3


def cavity_polytropic_constant(omega, volume: float, surface_area: float | None, gas: Gas,
                               model: str = "viscothermal"):
    r"""The polytropic constant n of a cavity's gas (module docstring).

    Parameters
    ----------
    omega : float, complex or array_like
        Angular frequency, rad/s (``exp(i omega t)``; complex for eigenvalue searches).
    volume : float
        V, m^3 (> 0).
    surface_area : float or None
        S, the cavity's wetted surface, m^2 (> 0; needed by ``"viscothermal"`` only).
    gas : Gas
    model : {"adiabatic", "isothermal", "viscothermal"}

    Returns
    -------
    complex or ndarray
        n: gamma, 1, or the slab's :math:`n(s\sigma)` at the hydraulic width ``2 V / S``
        (:func:`~skfem_narrowgap.physics.narrow_gap.gap_coefficients`); ``1 <= abs(n) <= gamma``.
    """
    check_positive("volume", volume, "m^3")
    if model not in CAVITY_MODELS:
        raise ValueError(f"model must be one of {CAVITY_MODELS}, got {model!r}")
    om = np.asarray(omega)
    if model == "adiabatic":
        return np.full(om.shape, gas.gamma, dtype=complex)[()]
    if model == "isothermal":
        return np.ones(om.shape, dtype=complex)[()]
    if surface_area is None:
        raise ValueError("surface_area (S, m^2) is needed by model 'viscothermal': the thermal "
                         "boundary layer works on the hydraulic width 2 V / S")
    check_positive("surface_area", surface_area, "m^2")
    width = 2.0 * volume / surface_area
    n = gap_coefficients(om if om.ndim else complex(om), width, gas, "viscothermal",
                         warn=False)[1]
    return np.asarray(n, dtype=complex)[()]


class _Compliance:
    """``-V / (n(omega) p0)`` (m^3/Pa), the coefficient of the cavity's diagonal (picklable);
    warns once when the cavity is not small against the wavelength."""

    def __init__(self, cavity: Cavity, gas: Gas) -> None:
        self.cavity, self.gas, self.warned = cavity, gas, False

    def __call__(self, omega: complex) -> complex:
        c = self.cavity
        if not self.warned and complex(omega).imag == 0:  # a harmonic frequency
            size = abs(complex(omega)) * c.volume ** (1 / 3) / self.gas.speed_of_sound
            if size > LUMPED_CAVITY_LIMIT:
                self.warned = True
                hz = abs(complex(omega)) / (2 * math.pi)
                warn_validity(f"cavity {c.name!r}: omega V^(1/3) / c0 = {size:.3g} exceeds "
                              f"{LUMPED_CAVITY_LIMIT:g} at {hz:.4g} Hz: the cavity is not "
                              "small against the wavelength and its pressure is not uniform "
                              "(a lumped volume)", 3)
        n = cavity_polytropic_constant(omega, c.volume, c.surface_area, self.gas, c.model)
        return complex(-c.volume / (n * self.gas.mean_pressure))


class Cavity(BlockBase):
    r"""A closed volume with one pressure unknown (module docstring).

    Parameters
    ----------
    volume : float
        V, m^3 (> 0).
    gas : Gas, optional
        The gas in it; None (default): the gas of the system's first gap (``PAPER_AIR``
        without one).
    model : {"adiabatic", "isothermal", "viscothermal"}
        The polytropic constant n of the compliance ``V / (n p0)``.
    surface_area : float, optional
        The wetted surface S, m^2 (> 0), for ``"viscothermal"`` (hydraulic width 2 V / S).
    faces : sequence of (int, int, callable or None)
        ``(structure index, sigma, q)``: a structure's face displacing the cavity's volume by
        ``sigma int q w dA`` (sigma +1: its +w enlarges the cavity; q(x, y) in [0, 1] the
        part of the face over the cavity, x, y in m; None: the whole face).
    edges : sequence of (int, str)
        ``(gap index, lumped edge name)``: a gap edge opening into the cavity; then the
        cavity's pressure is that edge's unknown (at most one edge; name the rims of several
        openings of one gap as one boundary).
    name : str
        Names the cavity's field (``"cavity " + name``) and terms.

    Raises
    ------
    ValueError
        V or S not > 0, an unknown model, sigma not +-1, more than one edge, a structure or
        gap index out of range (when the system is built), an edge that is not lumped.
    TypeError
        A face's q that is not callable.

    Notes
    -----
    With its own unknown and only faces on its row, the eigen search eliminates it exactly
    (:class:`CavityReduction`); an edge cavity or one with a hole into it has no reduction
    of its own (the blocks' unknowns are then eliminated together by one sparse LU per
    frequency, exact too).
    Its own resonance, a Helmholtz resonator with a hole, is
    :meth:`HoleChannel.lowest_frequency <skfem_narrowgap.coupled.holes.HoleChannel.
    lowest_frequency>`'s. SI units, ``exp(i omega t)``.

    Examples
    --------
    >>> from skfem_narrowgap.coupled.cavity import Cavity
    >>> box = Cavity(1e-3, model="isothermal", faces=[(0, -1, None)], name="box")
    >>> f"{box.compliance(2 * 3.141592653589793 * 100.0, box.resolved_gas(None)).real:.4g}"
    '1.011e-08'
    """

    def __init__(self, volume: float, *, gas: Gas | None = None, model: str = "adiabatic",
                 surface_area: float | None = None,
                 faces: Sequence[tuple[int, int, Callable | None]] = (),
                 edges: Sequence[tuple[int, str]] = (), name: str = "cavity") -> None:
        check_positive("volume", volume, "m^3")
        if model not in CAVITY_MODELS:
            raise ValueError(f"model must be one of {CAVITY_MODELS}, got {model!r}")
        if surface_area is not None:
            check_positive("surface_area", surface_area, "m^2")
        elif model == "viscothermal":
            raise ValueError("surface_area (S, m^2) is needed by model 'viscothermal': the "
                             "thermal boundary layer works on the hydraulic width 2 V / S")
        if gas is not None:
            check_gas(gas)
        if not isinstance(name, str) or not name:
            raise ValueError(f"name must be a non-empty str, got {name!r}")
        self.volume, self.model, self.surface_area = float(volume), model, surface_area
        self.gas, self.name = gas, name
        self.faces = tuple(self._face(k, f) for k, f in enumerate(faces))
        self.edges = tuple((int(g), str(e)) for g, e in edges)
        if len(self.edges) > 1:
            raise ValueError(f"edges: a cavity opens to at most one lumped gap edge, got "
                             f"{len(self.edges)} ({self.edges}); name the rims of several "
                             "openings as one boundary of the gap mesh")

    @staticmethod
    def _face(k: int, face) -> tuple[int, int, Callable | None]:
        try:
            i, sigma, q = face
        except (TypeError, ValueError):
            raise ValueError(f"faces[{k}] must be (structure index, sigma, q or None), got "
                             f"{face!r}") from None
        if isinstance(i, bool) or not isinstance(i, numbers.Integral) or i < 0:
            raise ValueError(f"faces[{k}]: the structure index must be an integer >= 0, got "
                             f"{i!r}")
        if sigma not in (1, -1):
            raise ValueError(f"faces[{k}]: sigma must be +1 (the face's +w enlarges the "
                             f"cavity) or -1, got {sigma!r}")
        if q is not None and not callable(q):
            raise TypeError(f"faces[{k}]: q must be None or a function q(x, y) in [0, 1], "
                            f"got {type(q).__name__}")
        return int(i), int(sigma), q

    # ------------------------------------------------------------------ properties
    @property
    def field(self) -> str:
        """The name of the cavity's pressure unknown (when it has its own)."""
        return "cavity " + self.name if self.name != "cavity" else "cavity"

    def resolved_gas(self, system) -> Gas:
        """The cavity's gas: its own, else the system's first gap's (``PAPER_AIR``)."""
        if self.gas is not None:
            return self.gas
        gaps = getattr(system, "gaps", None) or []
        return gaps[0].gas if gaps else PAPER_AIR

    def polytropic_constant(self, omega, gas: Gas):
        """n(omega) of the cavity (:func:`cavity_polytropic_constant`)."""
        return cavity_polytropic_constant(omega, self.volume, self.surface_area, gas,
                                          self.model)

    def compliance(self, omega, gas: Gas) -> complex:
        """``C = V / (n p0)``, m^3/Pa, at ``omega`` (rad/s)."""
        return self.volume / (self.polytropic_constant(omega, gas) * gas.mean_pressure)

    def pressure_index(self, system) -> int:
        """The global row (in ``system.dofs``) of the cavity's pressure: its own unknown, or
        the lumped gap edge's it opens to."""
        if self.edges:
            g, edge = self.edges[0]
            return self._gap_block(system, g).edge_index(system, edge)
        return int(system.dofs.block(self.field).start)

    def pressure(self, system, x: np.ndarray) -> np.ndarray:
        """The cavity's pressure (Pa) in the state(s) ``x`` ((n,) or (n, k)) of ``system``."""
        return np.asarray(x)[self.pressure_index(system)]

    @staticmethod
    def _gap_block(system, g: int):
        if not 0 <= g < len(system.gap_blocks):
            raise ValueError(f"edges: gap index {g} is outside the system's gaps [0, "
                             f"{len(system.gap_blocks) - 1}]")
        return system.gap_blocks[g]

    def face_vector(self, system, k: int) -> np.ndarray:
        """``c = int q phi dA`` (m^2) of face ``k`` on its structure's free DOFs."""
        i, _, q = self.faces[k]
        if i >= len(system.plates):
            raise ValueError(f"faces[{k}]: structure index {i} is outside the system's "
                             f"structures [0, {len(system.plates) - 1}]")
        face = system.plates[i].face
        x = face.values.x
        if q is None:
            weight = np.ones(face.values.dx.shape)
        else:
            weight = np.broadcast_to(np.asarray(q(x[0], x[1]), dtype=float),
                                     face.values.dx.shape)
            if not np.all(np.isfinite(weight)) or weight.min() < 0 or weight.max() > 1:
                raise ValueError(f"faces[{k}]: q must return a value in [0, 1] at every point "
                                 f"of the face, got [{weight.min():.3g}, {weight.max():.3g}]")
        return np.asarray(face.load(weight)).real[system.free[i]]

    # ------------------------------------------------------------------ the block contract
    def fields(self, system) -> list[Field]:
        if self.edges:  # the edge's unknown is the cavity's: check that it is one
            g, edge = self.edges[0]
            try:
                self._gap_block(system, g).edge_unknown(edge)
            except KeyError as err:
                raise ValueError(f"Cavity {self.name!r}: {err.args[0]}") from None
            return []
        return [Field(self.field, 1, np.array([0]))]

    def terms(self, system) -> list[Term]:
        n, row = system.n, self.pressure_index(system)
        gas = self.resolved_gas(system)
        out = [Term(f"{self.field} compliance", sp.csr_matrix(([1.0], ([row], [row])),
                                                             shape=(n, n)),
                    _Compliance(self, gas))]
        rows, cols, vals = [], [], []
        for k, (i, sigma, _) in enumerate(self.faces):
            c = self.face_vector(system, k)
            start = int(system.dofs.block(f"plate {i}").start)
            nz = np.flatnonzero(c)
            rows += [np.full(nz.size, row), start + nz]
            cols += [start + nz, np.full(nz.size, row)]
            vals += [-sigma * c[nz], -sigma * c[nz]]
        if rows:
            A = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows),
                                                      np.concatenate(cols))), shape=(n, n))
            out.append(Term(f"{self.field} faces", A, constant(1.0)))
        return out

    def reduction(self, red) -> CavityReduction | None:
        """The exact elimination of the cavity's own pressure onto the vacuum modes
        (:class:`CavityReduction`), or None when it has no unknown of its own (an edge
        cavity: the gap's rows) or another block acts on its row (a hole into it): then the
        search eliminates the blocks' unknowns together by sparse LU (exact too)."""
        system = red.system
        if self.edges:
            return None
        row = self.pressure_index(system)
        own = {f"{self.field} compliance", f"{self.field} faces"}
        if rows_shared(system, slice(row, row + 1), own, self):
            return None
        return CavityReduction(self, red)


class CavityReduction:
    r"""A cavity's pressure eliminated exactly onto the vacuum modes :math:`\Phi`: with
    ``g = Phi^T c_sigma`` (:math:`c_\sigma = \sum \sigma c`, m^2 per unit modal amplitude),
    the cavity's row :math:`-C p_c - g^T v = 0` gives :math:`p_c = -g^T v / C` and the
    structures' rows gain :math:`g g^T / C` (the gas spring ``n p0 g g^T / V``, N/m per unit
    modal amplitude): ``load(omega) = -g g^T / C(omega)``, subtracted from T_r."""

    def __init__(self, cavity: Cavity, red) -> None:
        system = red.system
        self.cavity, self.red = cavity, red
        self.gas = cavity.resolved_gas(system)
        c = np.zeros(system.n_plate)
        for k, (i, sigma, _) in enumerate(cavity.faces):
            block = system.dofs.block(f"plate {i}")
            c[block] += sigma * cavity.face_vector(system, k)
        self.g = red.phi.T @ c
        self.compliance = _Compliance(cavity, self.gas)

    def load(self, om: complex) -> np.ndarray:
        return np.outer(self.g, self.g) / complex(self.compliance(om))  # = -g g^T / C

    def batch(self, oms: np.ndarray) -> np.ndarray:
        return np.array([self.load(om) for om in oms])

    def start(self, om: complex, v: np.ndarray) -> np.ndarray:
        return np.array([(self.g @ v) / complex(self.compliance(om))])  # -g^T v / C
