"""The plate material: the bending stiffness matrix D and the mass per area, isotropic or
orthotropic (Kirchhoff plates, paper eq. 32). SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..._checks import check_finite, check_in_range, check_nonnegative, check_positive

__all__ = ["PlateMaterial"]


@dataclass(frozen=True, eq=False)
class PlateMaterial:
    """Bending stiffness matrix ``D`` (3x3, N m, Voigt: kxx, kyy, 2kxy) and ``mass_per_area``
    (kg/m^2, structural plus non-structural) of a plate of uniform thickness (m, if known)."""

    D: np.ndarray
    mass_per_area: float
    thickness: float | None = None

    def __post_init__(self):
        D = np.array(self.D, dtype=float)
        if D.shape != (3, 3) or not np.all(np.isfinite(D)) or not np.allclose(D, D.T):
            raise ValueError(f"D must be a finite symmetric 3x3 matrix in N m, got {self.D!r}")
        if np.linalg.eigvalsh(D).min() <= 0.0:
            raise ValueError(f"D must be positive definite (valid: eigenvalues > 0), got {D!r}")
        object.__setattr__(self, "D", D)
        check_positive("mass_per_area", self.mass_per_area, "kg/m^2")

    def __repr__(self) -> str:
        """One line: the entries of D (N m, 5 significant digits; D16 and D26 only when not
        zero), the mass per area (kg/m^2) and the thickness (m, when known)."""
        D = self.D
        names = [("D11", 0, 0), ("D22", 1, 1), ("D12", 0, 1), ("D66", 2, 2)]
        names += [(n, i, j) for n, i, j in (("D16", 0, 2), ("D26", 1, 2)) if D[i, j] != 0.0]
        stiffness = ", ".join(f"{n} = {D[i, j]:.5g}" for n, i, j in names)
        thickness = "" if self.thickness is None else f", thickness = {self.thickness:.5g} m"
        return (f"PlateMaterial({stiffness} N m, mass_per_area = {self.mass_per_area:.5g} "
                f"kg/m^2{thickness})")

    @classmethod
    def isotropic(cls, E: float, nu: float, thickness: float, density: float,
                  nonstructural_mass: float = 0.0) -> PlateMaterial:
        r"""Isotropic plate, :math:`D = E t^3 / (12 (1 - \nu^2))`.

        Parameters
        ----------
        E : float
            Young's modulus in Pa.
        nu : float
            Poisson's ratio in (-1, 0.5).
        thickness : float
            Plate thickness t in m.
        density : float
            Density in kg/m^3.
        nonstructural_mass : float, optional
            Added mass per area in kg/m^2 (e.g. solar cells).
        """
        check_positive("E", E, "Pa")
        check_in_range("nu", nu, -1.0, 0.5, closed="neither")
        check_positive("thickness", thickness, "m")
        check_positive("density", density, "kg/m^3")
        check_nonnegative("nonstructural_mass", nonstructural_mass, "kg/m^2")
        Dp = E * thickness**3 / (12.0 * (1.0 - nu**2))
        D = Dp * np.array([[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, 0.5 * (1.0 - nu)]])
        return cls(D, density * thickness + nonstructural_mass, thickness)

    @classmethod
    def orthotropic(cls, D11: float, D22: float, D12: float, D66: float, mass_per_area: float,
                    thickness: float | None = None) -> PlateMaterial:
        r"""Orthotropic plate (axes x, y) from its bending stiffnesses in N m.

        The bending energy density is :math:`\tfrac12 (D_{11} w_{,xx}^2 + 2 D_{12} w_{,xx}
        w_{,yy} + D_{22} w_{,yy}^2 + 4 D_{66} w_{,xy}^2)`, e.g. a honeycomb sandwich panel.

        Parameters
        ----------
        D11, D22, D12, D66 : float
            Bending stiffnesses in N m; positive definite: D11, D22, D66 > 0,
            D12^2 < D11 D22.
        mass_per_area : float
            Total mass per area in kg/m^2 (including non-structural mass).
        thickness : float, optional
            Thickness in m, for information only.
        """
        for name, value in (("D11", D11), ("D22", D22), ("D66", D66)):
            check_positive(name, value, "N m")
        check_finite("D12", D12)
        if D12**2 >= D11 * D22:
            raise ValueError(f"D12 must satisfy D12^2 < D11 D22 = {D11 * D22!r} (N m)^2, "
                             f"got D12 = {D12!r}")
        D = np.array([[D11, D12, 0.0], [D12, D22, 0.0], [0.0, 0.0, D66]], dtype=float)
        return cls(D, mass_per_area, thickness)

    @classmethod
    def orthotropic_from_moduli(cls, E1: float, E2: float, nu12: float, G12: float,
                                thickness: float, density: float,
                                nonstructural_mass: float = 0.0) -> PlateMaterial:
        r"""Homogeneous orthotropic plate from engineering constants.

        :math:`D_{11} = E_1 t^3 / (12 (1 - \nu_{12} \nu_{21}))`, :math:`D_{22} = E_2 t^3 /
        (12 (1 - \nu_{12} \nu_{21}))`, :math:`D_{12} = \nu_{12} D_{22}`, :math:`D_{66} = G_{12}
        t^3 / 12`, with :math:`\nu_{21} = \nu_{12} E_2 / E_1`.

        Parameters
        ----------
        E1, E2 : float
            Young's moduli along x and y in Pa.
        nu12 : float
            Major Poisson's ratio; :math:`\nu_{12}^2 < E_1 / E_2`.
        G12 : float
            In-plane shear modulus in Pa.
        thickness : float
            Thickness in m.
        density : float
            Density in kg/m^3.
        nonstructural_mass : float, optional
            Added mass per area in kg/m^2.
        """
        for name, value in (("E1", E1), ("E2", E2), ("G12", G12)):
            check_positive(name, value, "Pa")
        check_positive("thickness", thickness, "m")
        check_positive("density", density, "kg/m^3")
        check_nonnegative("nonstructural_mass", nonstructural_mass, "kg/m^2")
        check_in_range("nu12", nu12, -np.sqrt(E1 / E2), np.sqrt(E1 / E2), closed="neither")
        c = thickness**3 / (12.0 * (1.0 - nu12**2 * E2 / E1))
        return cls.orthotropic(E1 * c, E2 * c, nu12 * E2 * c, G12 * thickness**3 / 12.0,
                               density * thickness + nonstructural_mass, thickness)
