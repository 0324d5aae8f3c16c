r"""The outer air of a rigid rectangular panel's face, as polynomials in omega: the baffled
radiation (:class:`RigidFaceRadiation`, the Rayleigh integral's power series reduced to the
rigid motion) and the face in free space (:class:`FreeRigidFaceRadiation`, the potential flow
around the free plate, half of it per face). The load is the sign of
:class:`~skfem_narrowgap.reference.rigid.RigidPanel`'s ``gap_load`` (omega^2 times the
radiation mass at low frequency), valid at complex omega (eigenfrequency searches); time
dependence ``exp(i omega t)``, SI units.
"""

from __future__ import annotations

import math

import numpy as np

from ..._checks import check_positive
from ...physics.gas import PAPER_AIR, Gas
from ..meshes.rectangle import rectangle_mesh
from ..plates.kirchhoff import Plate
from ..plates.material import PlateMaterial
from .baffled import BaffledRadiation
from .unbaffled import (
    FreePlate,
    dipole_resistance,
    graded_rectangle_mesh,
    lateral_quadrupole_resistance,
    richardson,
)

__all__ = ["RigidFaceRadiation", "FreeRigidFaceRadiation", "MOTIONS"]

#: The rigid motions of a face: heave ``w = 1`` and the rotation ``w = x`` about ``x = 0``.
MOTIONS = ("heave", "rotation")


def _check_motion(motion: str) -> None:
    if motion not in MOTIONS:
        raise ValueError(f"motion must be one of {MOTIONS}, got {motion!r}")


class RigidFaceRadiation:
    r"""The baffled radiation of a rigid panel's outer face as a polynomial in omega.

    The plate's :meth:`~skfem_narrowgap.fe.outer_air.baffled.BaffledRadiation.series_matrices`
    ``A_n`` and coefficients ``f_n(omega)`` are reduced once to the scalars
    ``r^T A_n r``; the load is then
    :math:`L(\omega) = -r^T D(\omega) r = -\sum_n f_n(\omega)\, r^T A_n r`, a polynomial in
    omega, valid at complex omega (the eigenfrequency search).

    Parameters
    ----------
    lx, ly : float
        Half-lengths of the rectangular face ``[-lx, lx] x [-ly, ly]``, m.
    motion : {"heave", "rotation"}
        The rigid motion ``r = 1`` (load in N/m) or ``r = x``, the rotation about the axis
        ``x = 0`` parallel to y (load in N m/rad).
    n_elements : int
        BFS elements per side on the panel's face.
    n_terms : int
        Terms of the series beyond the static one.
    gas : Gas
        The outer air (density and speed of sound).
    """

    def __init__(self, lx: float, ly: float, motion: str = "heave", n_elements: int = 2,
                 n_terms: int = 6, gas: Gas = PAPER_AIR) -> None:
        check_positive("lx", lx, "m")
        check_positive("ly", ly, "m")
        _check_motion(motion)
        # the radiation depends on the face's geometry and element only, not on the material
        material = PlateMaterial.isotropic(E=7e10, nu=0.3, thickness=1e-3, density=2700.0)
        plate = Plate(rectangle_mesh(lx, ly, n_elements, n_elements), material)
        dofs = plate.dof_basis.get_dofs(nodes=np.arange(plate.mesh.nvertices)).nodal
        r = np.zeros(plate.ndofs)
        if motion == "heave":
            r[dofs["u"]] = 1.0
        else:  # w = x: the value x at the vertices, the slope w_x = 1
            r[dofs["u"]] = plate.mesh.p[0]
            r[dofs["u_x"]] = 1.0
        self.motion, self.gas, self.n_terms = motion, gas, int(n_terms)
        self.mode = r
        self.radiation = BaffledRadiation(plate, gas)
        mats = self.radiation.series_matrices(self.n_terms)
        coefs = self.radiation.series_coefficients(self.n_terms)
        #: r^T A_n r: the static term (m^3, or m^5 for rotation), then the distance moments
        self.reduced = tuple(float(r @ A @ r) for A in mats)
        #: (power, coefficient) of L(omega) = sum coefficient * omega**power
        self.terms = tuple((c.n, -c.a * s) for c, s in zip(coefs, self.reduced, strict=True))
        #: the face's diameter (m): the largest distance of two of its points
        self.diameter = 2.0 * math.hypot(lx, ly)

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
        <skfem_narrowgap.fe.outer_air.baffled.BaffledRadiation.matrix>` (no series), for checks."""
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


class FreeRigidFaceRadiation:
    r"""The outer face of a rigid rectangular panel in free space (no baffle): a polynomial in
    omega.

    The plate of the panel (:class:`~skfem_narrowgap.fe.outer_air.unbaffled.FreePlate` on
    :func:`~skfem_narrowgap.fe.outer_air.unbaffled.graded_rectangle_mesh`, two meshes
    extrapolated) in unbounded air, moving in the rigid mode (``v = 1`` heave, ``v = x``
    rotation about ``x = 0``), has the added mass (or inertia) ``M`` of both faces; the
    potential is odd across the plate, so the outer face carries ``M / 2`` and half the
    radiation resistance, and the inner face's half is replaced by the gap. The load, the sign
    of :class:`RigidFaceRadiation` (``-D``, N/m or N m/rad), is

    .. math::

        L(\omega) = \omega^2 \frac{M}{2} - i\omega \frac{R(\omega)}{2}, \qquad
        R = \frac{\omega^4 M^2}{12\pi\rho_0 c_0^3} \;\text{(heave)}, \quad
        R = \frac{\omega^6 M^2}{60\pi\rho_0 c_0^5} \;\text{(rotation)}

    (:func:`~skfem_narrowgap.fe.outer_air.unbaffled.dipole_resistance`, moment ``M/rho_0``;
    :func:`~skfem_narrowgap.fe.outer_air.unbaffled.lateral_quadrupole_resistance`), valid at
    complex omega. Neglected: the mass's own change with frequency, relative order
    ``(k l)^2`` (6e-3 at 8.5 Hz for the paper's translating panel).

    Parameters
    ----------
    lx, ly : float
        Half-lengths of the face, m.
    motion : {"heave", "rotation"}
    n_elements : tuple of two int
        Graded cells per side of the coarse and the fine mesh (fine / coarse = the ratio of
        the extrapolation).
    gas : Gas
    """

    def __init__(self, lx: float, ly: float, motion: str = "heave",
                 n_elements: tuple[int, int] = (12, 16), gas: Gas = PAPER_AIR) -> None:
        check_positive("lx", lx, "m")
        check_positive("ly", ly, "m")
        _check_motion(motion)
        n = tuple(n_elements)
        if len(n) != 2 or not n[0] < n[1]:
            raise ValueError(f"n_elements must be two cell counts, coarse < fine, got "
                             f"{n_elements!r}")

        def mode(x, y):
            return 1.0 + 0.0 * x if motion == "heave" else x

        masses = [FreePlate(graded_rectangle_mesh(lx, ly, k), gas).added_mass(mode)
                  for k in n]
        self.motion, self.gas, self.n_elements = motion, gas, n
        #: the free plate's added mass or inertia, both faces (kg or kg m^2), extrapolated
        self.free_mass = richardson(*masses, ratio=n[1] / n[0])
        #: relative change of the finer mesh's value by the extrapolation
        self.extrapolation_change = abs(masses[1] / self.free_mass - 1)
        moment = self.free_mass / gas.density
        if motion == "heave":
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
        :meth:`RigidFaceRadiation.load`; ``omega`` (rad/s) a number, complex allowed, or an
        array."""
        return sum(a * omega**n for n, a in self.terms)
