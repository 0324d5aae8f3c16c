r"""The electrostatic spring of a polarised gap as a block: the negative stiffness per unit
area that a bias voltage across a narrow gap adds to the structure facing the electrode.

A structure's face (a conductor, or carrying an electrode) and a fixed electrode parallel to
it a distance :math:`h_0` (m) away, with a constant bias voltage :math:`V` (V) between them
(a condenser microphone's backplate, a MEMS plate over its drive electrode). Locally the two
are a parallel-plate capacitor (the gap is narrow: fringing at the electrode's edge is left
out), whose field :math:`E = V/h` pulls the face towards the electrode with the pressure

.. math:: p_e = \frac{\varepsilon E^2}{2} = \frac{\varepsilon V^2}{2 h^2}

(Pa; the Maxwell stress on a conductor, :math:`\varepsilon = \varepsilon_r \varepsilon_0`,
:math:`\varepsilon_0` = 8.8541878128e-12 F/m, CODATA 2018). Let the face move by
:math:`w` (m, +z); the gap to an electrode below becomes :math:`h = h_0 + w` and the force per
area along +z is :math:`f = -\varepsilon V^2 / (2 (h_0 + w)^2)`; to an electrode above,
:math:`h = h_0 - w` and :math:`f = +\varepsilon V^2 / (2 (h_0 - w)^2)`. Either way, to first
order in :math:`w`,

.. math:: f = f_0 + \frac{\varepsilon V^2}{h_0^3}\, w, \qquad
          k_e = -\frac{\partial f}{\partial w} = -\frac{\varepsilon V^2}{h_0^3}

(N/m^3: a spring per unit area, negative: the attraction grows as the gap closes). The
static part :math:`f_0 = \mp \varepsilon V^2 / (2 h_0^2)` only sets the equilibrium about
which the structure vibrates (:math:`h_0` is the gap there); the linear problem keeps
:math:`k_e`. In the weak form the spring adds :math:`\int k_e w w' \, dA` over the
electrode's part of the face to the structure's stiffness,

.. math:: K_e = -\frac{\varepsilon V^2}{h_0^3} \int_{electrode} \phi_i \phi_j \, dA
          = -\frac{\varepsilon V^2}{h_0^3}\, A_w ,

:math:`A_w` the face's area matrix (:meth:`Face.area_matrix
<skfem_narrowgap.fe.face.Face.area_matrix>`, weighted by the electrode's coverage), in N/m
per unit DOF. It is frequency-independent and belongs to the structure (:meth:`~
ElectrostaticSpring.structure_stiffness`): the vacuum modes the eigen search reduces onto
include it. A structure whose mass is :math:`\mu A_w` (a membrane, a Kirchhoff plate without
rotary inertia, :math:`\mu` kg/m^2) keeps its mode shapes under a uniform spring and every
mode moves to :math:`\omega^2 = \omega_0^2 - \varepsilon V^2 / (h_0^3 \mu)`; a rigid piston
of mass :math:`m` on a spring :math:`k` with face area :math:`A` to
:math:`\omega^2 = (k - \varepsilon V^2 A / h_0^3) / m`, zero at :math:`\varepsilon V^2 A /
h_0^3 = k`. That is the limit of the linear problem at the fixed gap :math:`h_0`; the
classical pull-in voltage :math:`V_{pi} = \sqrt{8 k h_0^3 / (27 \varepsilon A)}`, where the
static equilibrium itself is lost at :math:`h = 2 h_0 / 3`, is the nonlinear static problem
in terms of the unloaded gap (Senturia, *Microsystem Design*, section 6.4.3). The sign of
:math:`V` does not matter (:math:`V^2`).

At constant charge (an open-circuit condenser microphone, biased through a resistor of
some GOhm: above the corner frequency of that resistor and the capacitance, the charge
:math:`Q` cannot follow the motion), the voltage moves with the gap. Each area element is a
parallel-plate capacitor, :math:`Q = \int_{el} \varepsilon V / h \, dA`; held at
:math:`Q_0 = \varepsilon V_0 A / h_0` (:math:`A = \int q \, dA` the electrode's area on the
face, :math:`q` its coverage), to first order in the gap change :math:`\delta h = s w`
(:math:`s = +1` for an electrode below the face, whose +w opens the gap, :math:`-1` above)

.. math:: V = V_0 + v, \qquad v = \frac{V_0}{h_0}\, \overline{\delta h}
          = s \frac{V_0}{h_0} \frac{1}{A} \int q w \, dA = s \frac{V_0}{h_0}\,\bar w ,

the open-circuit signal voltage (V), :math:`\bar w` the electrode-weighted mean
displacement. The pressure :math:`\varepsilon V^2 / (2 h^2)` then changes both with the gap
and with the voltage; the force per area along +z is, to first order,

.. math:: f - f_0 = \frac{\varepsilon V_0^2}{h_0^3}\,(w - \bar w)
          = -k_e\,(w - \bar w) :

the local spring :math:`k_e` acts only on the part of the motion that does not change the
capacitance. A rigid piston (:math:`w = \bar w`) feels no electrostatic spring at all (the
field :math:`E = Q / (\varepsilon A)` of a parallel-plate capacitor at constant charge does not
depend on the gap), a mode with :math:`\int q w \, dA = 0` the full :math:`k_e`. In the weak
form, with :math:`b_i = \int q \phi_i \, dA = A_w r` (:math:`r` the DOF vector of
:math:`w = 1`),

.. math:: K_Q = k_e \left(A_w - \frac{b b^T}{A}\right),

the constant-voltage stiffness with a rank-one correction. It is kept sparse with the signal
voltage :math:`v` as one more unknown (the field ``"voltage i"`` of size 1): the rows

.. math:: \begin{bmatrix} k_e A_w & \alpha b \\ \alpha b^T & -C_0 \end{bmatrix}
          \begin{bmatrix} U \\ v \end{bmatrix}, \qquad
          \alpha = s \frac{\varepsilon V_0}{h_0^2}, \quad C_0 = \frac{\varepsilon A}{h_0},

whose last row is the linearised charge, :math:`-\delta Q = -C_0 v + (\varepsilon V_0 / h_0^2)
\int q\, \delta h \, dA = 0`, and whose first rows carry the voltage's pressure change
:math:`\varepsilon V_0 v / h_0^2` (the AC drive of a signal voltage). Eliminating :math:`v =
\alpha b^T U / C_0` gives :math:`k_e A_w + \alpha^2 b b^T / C_0 = K_Q` exactly (:math:`\alpha^2
/ C_0 = -k_e / A`), and the solution holds the output voltage by name. :math:`C_0` is the
gap's own capacitance: a stray (passive) capacitance :math:`C_s` in parallel, or the
preamplifier's input capacitance, would divide the voltage by :math:`1 + C_s / C_0` and is
left out, like the bias resistor (the response is that above its corner frequency).

Left out: fringing fields, the electrical circuit beyond the two limits (constant voltage,
constant charge), the AC drive :math:`\varepsilon V v / h_0^2` of an imposed signal voltage
:math:`v` (a load on the face: :class:`~skfem_narrowgap.coupled.loads.OuterPressure`), and a
structural loss factor on the rank-one part (:class:`~skfem_narrowgap.coupled.blocks.
LossFactor` damps :math:`k_e A_w` with the rest of K, not the voltage's term).
"""

from __future__ import annotations

import numbers
from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

from ..solvers.coefficients import constant
from ..solvers.operator import Field, Term
from .blocks import BlockBase
from .layout import embed

__all__ = ["ElectrostaticSpring", "ChargeReduction", "EPSILON_0", "HELD", "SIDES"]

#: the vacuum permittivity, F/m (CODATA 2018)
EPSILON_0 = 8.8541878128e-12

#: what the bias network holds constant: the voltage (a stiff source) or the charge (a
#: high-resistance bias: an open-circuit condenser microphone)
HELD = ("voltage", "charge")

#: where the electrode lies relative to the face: below (-z: the face's +w opens the gap)
#: or above
SIDES = ("below", "above")


def _real(name: str, value, unit: str, valid: str, ok) -> float:
    """``float(value)`` for a finite real number for which ``ok`` holds, else an error naming
    the parameter, its value and its valid range."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number ({unit}; valid range: {valid}), got "
                        f"{value!r}")
    v = float(value)
    if not (np.isfinite(v) and ok(v)):
        raise ValueError(f"{name} must be a finite number in {valid} {unit}, got {value!r}")
    return v


def _choice(name: str, value, options: tuple, meaning: str) -> str:
    """``value`` if it is one of ``options``, else an error naming the parameter, its value
    and the options."""
    if value not in options:
        raise ValueError(f"{name} must be one of {options} ({meaning}), got {value!r}")
    return value


class ElectrostaticSpring(BlockBase):
    r"""The negative stiffness per unit area of a polarised gap, :math:`k_e = -\varepsilon
    V^2 / h_0^3` (module docstring), on one structure's face, at constant voltage or at
    constant charge.

    Parameters
    ----------
    voltage : float
        V, the bias (polarisation) voltage between the face and the electrode, V (any sign:
        the spring goes with V^2; the output voltage at constant charge with V).
    h0 : float
        The gap between the face and the electrode at the static equilibrium, m (> 0).
    structure : int
        The index of the structure whose face it acts on (0: the structure above the gap of a
        :class:`~skfem_narrowgap.coupled.panel.CoupledPanel`; i for plate i of a stack).
    electrode : callable, optional
        The electrode's coverage ``q(x, y)`` in [0, 1] (x, y in m; arrays in, arrays out):
        1 where the electrode faces the structure, 0 where not (a backplate smaller than the
        diaphragm, its holes). None (default): the whole face. A module-level function
        pickles (a system for a process pool); a lambda does not.
    relative_permittivity : float
        eps_r of the gas in the gap (> 0; 1 by default: air's 1.0006 is within the model's
        other approximations).
    held : {"voltage", "charge"}
        What the bias network holds constant. ``"voltage"`` (default): the spring ``k_e
        A_w`` on the structure, no unknown of its own. ``"charge"``: an open-circuit
        condenser (biased through a large resistor): the spring ``k_e (A_w - b b^T / A)``
        with the signal voltage as the unknown ``"voltage i"`` (V, i = ``structure``), read
        by :meth:`output_voltage`.
    side : {"below", "above"}
        Where the electrode lies: ``"below"`` (default; -z of the face, whose +w opens the
        gap, a membrane over its backplate) or ``"above"``. It sets the sign of the output
        voltage only.

    Attributes
    ----------
    stiffness_per_area : float
        k_e = -eps_r eps0 V^2 / h0^3, N/m^3 (<= 0).
    voltage_field : str
        The name of the signal voltage's unknown at constant charge, ``"voltage i"``.

    Raises
    ------
    ValueError
        A voltage or h0 not finite (h0 not > 0), a relative permittivity not > 0, a
        structure index < 0, ``held`` or ``side`` not one of the names above.
    TypeError
        A non-number voltage, h0 or permittivity; an electrode that is not callable.

    Notes
    -----
    A system takes it as one of its blocks, ``CoupledPanel(..., blocks=[spring])`` or
    ``PanelStack(..., blocks=[spring])``. Its local stiffness ``k_e A_w`` is the structures'
    (it joins their vacuum modes) and takes a structural loss factor with the rest of K; at
    constant charge the rank-one relief is the voltage's term (terms ``"electrode i"``),
    eliminated exactly in the vacuum-mode reduction of the eigen search
    (:class:`ChargeReduction`). Beyond the linear pull-in, where the softened stiffness is no
    longer positive, the structure has no stable equilibrium and the modal solvers' vacuum
    eigenvalues are meaningless. SI units; time dependence ``exp(i omega t)`` (the block is
    frequency-independent).

    Examples
    --------
    >>> from skfem_narrowgap import ElectrostaticSpring
    >>> spring = ElectrostaticSpring(voltage=200.0, h0=20e-6)
    >>> f"{spring.stiffness_per_area:.4g} N/m^3"
    '-4.427e+07 N/m^3'
    >>> ElectrostaticSpring(200.0, 20e-6, held="charge").voltage_field
    'voltage 0'
    """

    def __init__(self, voltage: float, h0: float, *, structure: int = 0,
                 electrode: Callable | None = None,
                 relative_permittivity: float = 1.0, held: str = "voltage",
                 side: str = "below") -> None:
        self.voltage = _real("voltage", voltage, "V", "(-inf, inf)", lambda v: True)
        self.h0 = _real("h0", h0, "m", "(0, inf)", lambda v: v > 0)
        self.relative_permittivity = _real("relative_permittivity", relative_permittivity,
                                           "(dimensionless)", "(0, inf)", lambda v: v > 0)
        if isinstance(structure, bool) or not isinstance(structure, numbers.Integral) \
                or structure < 0:
            raise ValueError(f"structure must be an index >= 0 (the structure the spring acts "
                             f"on), got {structure!r}")
        if electrode is not None and not callable(electrode):
            raise TypeError(f"electrode must be None or a function q(x, y) in [0, 1], got "
                            f"{type(electrode).__name__}")
        self.structure, self.electrode = int(structure), electrode
        self.held = _choice("held", held, HELD, "what the bias network holds constant")
        self.side = _choice("side", side, SIDES, "where the electrode lies relative to the face")

    @property
    def permittivity(self) -> float:
        """eps = eps_r eps0, F/m."""
        return self.relative_permittivity * EPSILON_0

    @property
    def stiffness_per_area(self) -> float:
        """k_e = -eps_r eps0 V^2 / h0^3 (N/m^3)."""
        return -self.permittivity * self.voltage**2 / self.h0**3

    @property
    def voltage_field(self) -> str:
        """The unknown of the signal voltage at constant charge: ``"voltage i"``."""
        return f"voltage {self.structure}"

    @property
    def sign(self) -> int:
        """s: the gap change is ``s w`` (+1 for an electrode below the face, -1 above)."""
        return 1 if self.side == "below" else -1

    def area_matrix(self, face) -> sp.csr_matrix:
        """``int q w w' dA`` (m^2) of the electrode's coverage q on ``face`` (a
        :class:`~skfem_narrowgap.fe.face.Face`), on the structure's DOFs."""
        if self.electrode is None:
            return face.area_matrix()
        x = face.values.x
        q = np.broadcast_to(np.asarray(self.electrode(x[0], x[1]), dtype=float),
                            face.values.dx.shape)
        if not np.all(np.isfinite(q)) or q.min() < 0 or q.max() > 1:
            raise ValueError(f"electrode must return a coverage in [0, 1] at every point of "
                             f"the face, got values in [{q.min():.3g}, {q.max():.3g}]")
        return face.area_matrix(q)

    def structure_index(self, system) -> int:
        """The index of the structure in ``system`` (checked against its structures)."""
        i = self.structure
        if i >= len(system.plates):
            raise ValueError(f"ElectrostaticSpring.structure must be an index in [0, "
                             f"{len(system.plates) - 1}] (the system's structures), got {i}")
        return i

    def electrode_vector(self, system) -> np.ndarray:
        """``b = int q phi_i dA = A_w r`` (m^2) on all DOFs of the structure (r: its DOF
        vector of w = 1), so that ``b @ U`` is the electrode-weighted volume displacement
        ``int q w dA`` (m^3) of the DOF vector U."""
        i = self.structure_index(system)
        return np.asarray(self.area_matrix(system.plates[i].face) @ system.rigid_modes[i])

    def electrode_area(self, system) -> float:
        """A = int q dA (m^2): the electrode's area facing the structure's face."""
        i = self.structure_index(system)
        return float(system.rigid_modes[i] @ self.electrode_vector(system))

    def capacitance(self, system) -> float:
        """C0 = eps A / h0 (F): the gap's own (parallel-plate) capacitance, no stray
        capacitance."""
        area = self.electrode_area(system)
        if not area > 0:
            raise ValueError(f"the electrode covers no part of the face of structure "
                             f"{self.structure} (int q dA = {area:.3g} m^2): give an "
                             f"electrode(x, y) that is 1 somewhere on the face")
        return self.permittivity * area / self.h0

    def coupling(self, system) -> float:
        """alpha = s eps V0 / h0^2 (Pa/V, the electrostatic pressure per volt of signal)."""
        return self.sign * self.permittivity * self.voltage / self.h0**2

    def output_voltage(self, system, displacement) -> np.ndarray:
        r"""The open-circuit signal voltage :math:`v = s (V_0 / h_0) \bar w` (V) of the
        structure's displacement at constant charge, which the unknown
        :attr:`voltage_field` of the solution equals.

        Parameters
        ----------
        system : CoupledSystem
            The system the spring is a block of.
        displacement : array_like
            The structure's DOF vector(s), shape (ndofs,) or (n_f, ndofs) (m and rad: a
            :class:`~skfem_narrowgap.coupled.harmonic_result.HarmonicResponse`'s
            ``displacement[i]``); relative to the electrode (under a base motion the
            electrode moves with the base: subtract it).

        Returns
        -------
        ndarray
            Shape () or (n_f,), V per unit of the load (V/Pa under a unit pressure).
        """
        if self.held != "charge":
            raise ValueError(f"output_voltage is the open-circuit voltage of a spring held at "
                             f"constant charge (held='charge'), got held={self.held!r}: at "
                             f"constant voltage the signal is a current")
        b = self.electrode_vector(system)
        U = np.asarray(displacement)
        if U.shape[-1] != b.size:
            raise ValueError(f"displacement must have {b.size} DOFs (structure "
                             f"{self.structure}) in its last axis, got shape {U.shape}")
        mean = (U @ b) / self.electrode_area(system)
        return self.sign * self.voltage / self.h0 * mean

    # ------------------------------------------------------------------ the block contract
    def structure_stiffness(self, system) -> sp.csr_matrix:
        """``k_e A_w`` (N/m per unit DOF) on the free DOFs of the structure, placed among
        all structures' free DOFs (at constant voltage and at constant charge alike: the
        charge's rank-one relief is :meth:`terms`)."""
        i = self.structure_index(system)
        f = system.free[i]
        A = self.area_matrix(system.plates[i].face)[f][:, f]
        return embed(self.stiffness_per_area * A, int(system.offsets[i]), system.n_plate)

    def fields(self, system) -> list[Field]:
        """At constant charge the signal voltage (V), one unknown ``"voltage i"``."""
        if self.held != "charge":
            return []
        return [Field(self.voltage_field, 1, np.array([0]))]

    def terms(self, system) -> list[Term]:
        """At constant charge the term ``"electrode i"`` (constant coefficient 1):
        ``alpha b`` (N/V) between the structure's free DOFs and the voltage, and ``-C0``
        (F) on the voltage (module docstring)."""
        if self.held != "charge":
            return []
        i = self.structure_index(system)
        rows = system.dofs.block(f"plate {i}")
        col = system.dofs.block(self.voltage_field).start
        b = self.electrode_vector(system)[system.free[i]]
        alpha, c0 = self.coupling(system), self.capacitance(system)
        k = np.flatnonzero(b)
        r = rows.start + k
        data = np.concatenate([alpha * b[k], alpha * b[k], [-c0]])
        ii = np.concatenate([r, np.full(k.size, col), [col]])
        jj = np.concatenate([np.full(k.size, col), r, [col]])
        n = system.dofs.n
        return [Term(f"electrode {i}", sp.csr_matrix((data, (ii, jj)), shape=(n, n)),
                     constant(1.0))]

    def reduction(self, red) -> ChargeReduction | None:
        """The voltage's exact elimination onto the vacuum modes of ``red``."""
        if self.held != "charge":
            return None
        return ChargeReduction(self, red)

    def __repr__(self) -> str:
        where = "the whole face" if self.electrode is None else "an electrode"
        return (f"ElectrostaticSpring(V = {self.voltage:g} V, h0 = {self.h0:g} m, "
                f"k_e = {self.stiffness_per_area:.4g} N/m^3 on {where} of structure "
                f"{self.structure}, constant {self.held})")


class ChargeReduction:
    r"""The signal voltage eliminated onto the vacuum modes :math:`\Phi` of a reduction: with
    :math:`g = \alpha \Phi^T b` (N/V per unit modal amplitude), its load on :math:`T_r` is
    :math:`Z = -g g^T / C_0` (:math:`T_r` gains the rank-one stiffness :math:`g g^T / C_0`),
    and the voltage of a start vector ``v`` is :math:`g^T v / C_0`."""

    def __init__(self, spring: ElectrostaticSpring, red) -> None:
        system = red.system
        i = spring.structure_index(system)
        rows = system.dofs.block(f"plate {i}")
        b = spring.electrode_vector(system)[system.free[i]]
        self.g = spring.coupling(system) * (red.phi[rows].T @ b)
        self.c0 = spring.capacitance(system)

    def load(self, omega: complex) -> np.ndarray:
        """What T_r loses: ``-g g^T / C0`` (m x m, N/m per unit modal amplitude)."""
        return -np.outer(self.g, self.g) / self.c0

    def batch(self, oms: np.ndarray) -> np.ndarray:
        return np.broadcast_to(self.load(0.0), (len(oms), self.g.size, self.g.size)).copy()

    def start(self, omega: complex, v: np.ndarray) -> np.ndarray:
        return np.atleast_1d(self.g @ v / self.c0)
