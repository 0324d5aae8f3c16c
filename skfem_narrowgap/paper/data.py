"""Data of the paper: the experiments of sections 3.1 and 3.2 (Tables I and II), the flexible
panel of section 4.4 (eq. 37, Table III) and the values quoted in its text.

Beltman, van der Hoogt, Spiering, Tijdeman, *Air loads on solar panels during launch*.
SI units; lengths are the paper's half-lengths l_x, l_y of a panel 2 l_x x 2 l_y.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = [
    "TranslatingExperiment",
    "RotatingExperiment",
    "TRANSLATING_PANEL",
    "ROTATING_PANEL",
    "TABLE_I",
    "TABLE_II",
    "TABLE_III",
    "FLEXIBLE_PANEL",
    "QUOTED",
]


@dataclass(frozen=True)
class TranslatingExperiment:
    """Rigid panel on springs translating normal to a wall (section 3.1, eq. 22)."""

    mass: float = 2.516  # kg
    spring_stiffness: float = 1178.0  # N/m, one spring
    n_springs: int = 8
    lx: float = 0.49  # m
    ly: float = 0.49  # m
    f_vacuum_stated_hz: float = 9.74  # "calculated to be 9.74 Hz"

    @property
    def stiffness(self) -> float:
        """Total spring stiffness, N/m (8 springs in parallel)."""
        return self.n_springs * self.spring_stiffness

    @property
    def f_vacuum_hz(self) -> float:
        """Vacuum frequency sqrt(K/m)/(2 pi) from eq. (22), Hz; 9.74 Hz as stated."""
        return math.sqrt(self.stiffness / self.mass) / (2 * math.pi)


@dataclass(frozen=True)
class RotatingExperiment:
    """Rigid panel on springs rotating about its central axis x = 0 (section 3.2, eq. 29)."""

    inertia: float = 1.53  # kg m^2
    spring_stiffness: float = 1959.0  # N/m, one spring
    n_springs: int = 8
    spring_arm: float = 0.644  # m
    lx: float = 0.835  # m
    ly: float = 0.645  # m
    f_vacuum_hz: float = 2.96  # measured/stated vacuum frequency, used (README point 4)

    @property
    def stiffness_from_springs(self) -> float:
        """Rotational stiffness 8 kappa l_spr^2 of eq. (29), N m/rad (10.4 Hz, not 2.96)."""
        return self.n_springs * self.spring_stiffness * self.spring_arm**2

    @property
    def stiffness(self) -> float:
        """Rotational stiffness I (2 pi f_vacuum)^2, N m/rad, from the stated 2.96 Hz."""
        return self.inertia * (2 * math.pi * self.f_vacuum_hz) ** 2


TRANSLATING_PANEL = TranslatingExperiment()
ROTATING_PANEL = RotatingExperiment()

#: Table I, the translating panel. Rows (h0 in mm, measured phase-resonance
#: frequency in Hz, damping ratio in %).
TABLE_I = (
    (50, 7.574, 0.29),
    (35, 7.254, 0.53),
    (25, 6.801, 0.94),
    (15, 6.035, 1.80),
    (10, 5.402, 3.52),
    (8, 4.977, 5.03),
    (6, 4.511, 8.04),
    (4, 3.809, 18.6),
    (3, 3.223, 44.1),
)

#: Table II, the rotating panel. Rows (h0 in mm, measured phase-resonance
#: frequency in Hz, damping ratio in %).
TABLE_II = (
    (50, 2.560, 0.52),
    (35, 2.471, 0.77),
    (25, 2.363, 1.20),
    (20, 2.280, 1.70),
    (15, 2.164, 2.60),
    (10, 1.967, 5.10),
    (8, 1.851, 7.60),
    (6, 1.712, 13.0),
    (4, 1.506, 31.0),
    (3, 1.421, 49.0),
)

#: Table III, the flexible panel in vacuum. Rows (mode, Blevins in Hz, B2000 in Hz).
TABLE_III = (
    (1, 34.09, 33.25),
    (2, 68.67, 68.58),
    (3, 136.4, 136.7),
    (4, 181.1, 182.3),
)

#: The flexible panel of section 4.4, eq. (37). Simply supported on the short sides
#: (x = +-l_x), free on the long sides; open gap edges; 16 x 16 elements in the paper.
FLEXIBLE_PANEL = {
    "density": 1122.2,  # kg/m^3
    "lx": 0.8375,  # m
    "ly": 0.625,  # m
    "youngs_modulus": 4.5444e13,  # N/m^2 (equivalent properties, with t = 1 mm)
    "poisson_ratio": 0.3,
    "thickness": 1e-3,  # m
    "gaps_mm": (2, 3, 4, 5, 6, 8, 10, 15, 20, 30, 50),
}

#: Numbers quoted in the text.
QUOTED = {
    "translating_added_mass_3mm_kg": 20.0,  # "the added mass for a gap of 3 mm is 20 kg"
    "translating_panel_mass_kg": 2.5,
    "rotating_added_inertia_3mm_kgm2": 5.5,  # "5.5 kg m^2"
    "flexible_added_mass_10mm_kg": 22.0,
    "flexible_added_mass_3mm_kg": 82.0,
    "translating_s_range": (1.9, 100.0),
    "rotating_s_range": (1.9, 55.0),
}
