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

Left out: fringing fields, the electrical circuit (the spring is that of a constant
voltage: at constant charge, an open-circuit condenser microphone above its bias network's
corner frequency, the local spring is partly cancelled by the voltage change that the mean
displacement brings), the AC drive :math:`\varepsilon V v / h_0^2` of a signal voltage
:math:`v` (a load on the face: :class:`~skfem_narrowgap.coupled.loads.OuterPressure`).
"""

from __future__ import annotations

import numbers
from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

from .blocks import BlockBase
from .layout import embed

__all__ = ["ElectrostaticSpring", "EPSILON_0"]

#: the vacuum permittivity, F/m (CODATA 2018)
EPSILON_0 = 8.8541878128e-12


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


class ElectrostaticSpring(BlockBase):
    r"""The negative stiffness per unit area of a polarised gap, :math:`k_e = -\varepsilon
    V^2 / h_0^3` (module docstring), on one structure's face.

    Parameters
    ----------
    voltage : float
        V, the bias (polarisation) voltage between the face and the electrode, V (any sign:
        the spring goes with V^2).
    h0 : float
        The gap between the face and the electrode at the static equilibrium, m (> 0).
    structure : int
        The index of the structure whose face it acts on (0: the structure above the gap of a
        :class:`~skfem_narrowgap.coupled.panel.CoupledPanel`; i for plate i of a stack).
    electrode : callable, optional
        The electrode's coverage ``q(x, y)`` in [0, 1] (x, y in m; arrays in, arrays out):
        1 where the electrode faces the structure, 0 where not (a backplate smaller than the
        diaphragm). None (default): the whole face. A module-level function pickles (a
        system for a process pool); a lambda does not.
    relative_permittivity : float
        eps_r of the gas in the gap (> 0; 1 by default: air's 1.0006 is within the model's
        other approximations).

    Attributes
    ----------
    stiffness_per_area : float
        k_e = -eps_r eps0 V^2 / h0^3, N/m^3 (<= 0).

    Notes
    -----
    A system takes it as one of its blocks, ``CoupledPanel(..., blocks=[spring])`` or
    ``PanelStack(..., blocks=[spring])``. Its stiffness is the structures' (it joins their
    vacuum modes) and takes a structural loss factor with the rest of K. Beyond the linear
    pull-in, where the softened stiffness is no longer positive, the structure has no stable
    equilibrium and the modal solvers' vacuum eigenvalues are meaningless.

    Examples
    --------
    >>> from skfem_narrowgap import ElectrostaticSpring
    >>> spring = ElectrostaticSpring(voltage=200.0, h0=20e-6)
    >>> f"{spring.stiffness_per_area:.4g} N/m^3"
    '-4.427e+07 N/m^3'
    """

    def __init__(self, voltage: float, h0: float, *, structure: int = 0,
                 electrode: Callable | None = None,
                 relative_permittivity: float = 1.0) -> None:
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

    @property
    def stiffness_per_area(self) -> float:
        """k_e = -eps_r eps0 V^2 / h0^3 (N/m^3)."""
        eps = self.relative_permittivity * EPSILON_0
        return -eps * self.voltage**2 / self.h0**3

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

    # ------------------------------------------------------------------ the block contract
    def structure_stiffness(self, system) -> sp.csr_matrix:
        """``k_e A_w`` (N/m per unit DOF) on the free DOFs of the structure, placed among
        all structures' free DOFs."""
        i = self.structure
        if i >= len(system.plates):
            raise ValueError(f"ElectrostaticSpring.structure must be an index in [0, "
                             f"{len(system.plates) - 1}] (the system's structures), got {i}")
        f = system.free[i]
        A = self.area_matrix(system.plates[i].face)[f][:, f]
        return embed(self.stiffness_per_area * A, int(system.offsets[i]), system.n_plate)

    def __repr__(self) -> str:
        where = "the whole face" if self.electrode is None else "an electrode"
        return (f"ElectrostaticSpring(V = {self.voltage:g} V, h0 = {self.h0:g} m, "
                f"k_e = {self.stiffness_per_area:.4g} N/m^3 on {where} of structure "
                f"{self.structure})")
