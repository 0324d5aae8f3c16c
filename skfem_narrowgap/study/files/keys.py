"""The keys of a study file and the checks of their values.

:data:`SECTIONS` lists the valid keys of every section, :data:`SWEEPABLE` the keys that take
one value or a list of values (the table columns of a study), with their unit and valid
range. :class:`KeyChecker` checks the values of one file: every mistake is a
:class:`StudyFileError` of one line, ``FILE: KEY = VALUE is not valid: WHAT IS VALID``. Every
number is in SI units, the unit in the key's name. The sections are turned into a study by
:func:`~skfem_narrowgap.study.files.read.read_study`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

from ..._checks import SizeLimitError, check_size
from ...physics.narrow_gap import Model

__all__ = ["StudyFileError", "Sweepable", "KeyChecker", "SECTIONS", "SWEEPABLE", "SUPPORTS",
           "COMPUTE", "MODELS", "DEFAULT_PRESSURE_PA", "DEFAULT_TEMPERATURE_K"]

#: Valid keys per section.
SECTIONS = {
    "study": ("name", "grid", "tag"),
    "mesh": ("file", "rectangle_m", "elements", "elements_y", "kind"),
    "plate": ("youngs_modulus_pa", "poisson_ratio", "thickness_m", "density_kg_m3",
              "nonstructural_mass_kg_m2", "supports"),
    "gap": ("h0_m", "model", "rarefaction", "open", "closed"),
    "gas": ("air", "pressure_pa", "temperature_k"),
    "rigid": ("mass_kg", "stiffness_n_m"),
    "compute": ("what", "n_modes", "target_hz", "tol", "frequency_hz", "force_at_m",
                "force_n", "outer_pressure_pa", "base_motion_m", "plate_points_m",
                "pressure_points_m", "method"),
    "run": ("workers", "scheduler", "out"),
}


class Sweepable(NamedTuple):
    """A sweepable key: its section, unit, valid range and meaning."""

    section: str
    unit: str
    low: float | None = None      # lower bound (None: none; not a number: a string key)
    open_low: bool = True         # the lower bound excluded
    high: float | None = None     # upper bound (None: none), always excluded
    meaning: str = ""


#: Sweepable keys, by parameter name (the table column).
SWEEPABLE = {
    "mesh": Sweepable("mesh", "", meaning="a mesh file (any format meshio reads)"),
    "elements": Sweepable("mesh", "", 1, False, meaning="elements per side"),
    "youngs_modulus_pa": Sweepable("plate", "Pa", 0.0, meaning="Young's modulus E"),
    "poisson_ratio": Sweepable("plate", "", -1.0, True, 0.5, meaning="Poisson's ratio"),
    "thickness_m": Sweepable("plate", "m", 0.0, meaning="the plate thickness t"),
    "density_kg_m3": Sweepable("plate", "kg/m^3", 0.0, meaning="the plate's density"),
    "nonstructural_mass_kg_m2": Sweepable("plate", "kg/m^2", 0.0, False,
                                          meaning="mass per area added to rho t"),
    "h0_m": Sweepable("gap", "m", 0.0, meaning="the gap width h0"),
    "model": Sweepable("gap", "", meaning="the model option"),
    "rarefaction": Sweepable("gap", "", meaning="the rarefaction model ('none': no slip)"),
    "pressure_pa": Sweepable("gas", "Pa", 0.0, meaning="the ambient pressure p0"),
    "temperature_k": Sweepable("gas", "K", 0.0, meaning="the absolute temperature T0"),
    "mass_kg": Sweepable("rigid", "kg", 0.0, meaning="the panel's mass"),
    "stiffness_n_m": Sweepable("rigid", "N/m", 0.0, meaning="the springs' total stiffness"),
}
FILE_KEY = "file"  # the TOML key of the swept parameter "mesh"
SUPPORTS = ("clamped", "simply_supported", "free")
COMPUTE = ("modes", "harmonic", "rigid")
MODELS = tuple(m.value for m in Model)
#: ``gap.rarefaction``: no slip, wall slip and temperature jump, the transition regime
#: (Reynolds model only), as ``rarefaction=None | "slip" | "transition"`` of GapFE
RAREFACTIONS = ("none", "slip", "transition")
DEFAULT_PRESSURE_PA = 101325.0
DEFAULT_TEMPERATURE_K = 288.15


class StudyFileError(ValueError):
    """A study file that cannot be run; the message names the file, the key and the value."""


def _is_number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) \
        and math.isfinite(value)


def _unit(unit: str) -> str:
    return f" {unit}" if unit else ""


class KeyChecker:
    """Checks the values of one study file; every error names the file and the key.

    Parameters
    ----------
    path : pathlib.Path
        The study file (its name starts every message).
    data : dict
        The file's TOML tables.
    """

    def __init__(self, path: Path, data: dict) -> None:
        self.path, self.data = path, data

    def error(self, text: str) -> StudyFileError:
        """``FILE: text``."""
        return StudyFileError(f"{self.path.name}: {text}")

    def fail(self, key: str, value, valid: str) -> StudyFileError:
        """``FILE: key = value is not valid: valid``."""
        return self.error(f"{key} = {value!r} is not valid: {valid}")

    def missing(self, key: str, valid: str) -> StudyFileError:
        """``FILE: missing key KEY (VALID)``."""
        return self.error(f"missing key {key} ({valid})")

    def section(self, name: str) -> dict:
        """The table ``[name]`` (empty if absent), its keys checked."""
        s = self.data.get(name, {})
        if not isinstance(s, dict):
            raise self.fail(name, s, f"[{name}] must be a table (a section)")
        for key in s:
            if key not in SECTIONS[name]:
                raise self.error(f"unknown key {name}.{key}; valid keys of [{name}]: "
                                 f"{', '.join(SECTIONS[name])}")
        return s

    def number(self, key: str, value, unit: str, low=None, open_low: bool = True,
               integer: bool = False, high=None):
        """A finite number (an integer if ``integer``) in the range of ``low`` (excluded if
        ``open_low``) and ``high`` (excluded), in ``unit``."""
        ok = _is_number(value) and (not integer or isinstance(value, int))
        if ok and low is not None:
            ok = value > low if open_low else value >= low
        if ok and high is not None:
            ok = value < high
        if not ok:
            kind = "an integer" if integer else "a finite number"
            if low is None and high is None:
                raise self.fail(key, value, f"must be {kind}{_unit(unit)}")
            lo = "-inf" if low is None else f"{low:g}"
            hi = "inf" if high is None else f"{high:g}"
            if high is None:
                rng = f" {'>' if open_low else '>='} {lo}{_unit(unit)}"
            elif low is None:
                rng = f" < {hi}{_unit(unit)}"
            else:
                rng = f" in {'(' if open_low else '['}{lo}, {hi}){_unit(unit)}"
            interval = f"{'(' if open_low or low is None else '['}{lo}, {hi}){_unit(unit)}"
            raise self.fail(key, value, f"must be {kind}{rng}; valid range {interval}")
        return value

    def size(self, key: str, value, count: int, what: str) -> int:
        """``count`` (of ``what``: points, frequencies, mesh cells), checked against the size
        limit (:func:`~skfem_narrowgap._checks.check_size`) before anything of that size is
        built."""
        try:
            return check_size("it", count, what)
        except SizeLimitError as exc:
            raise self.fail(key, value, str(exc)) from None

    def nonzero(self, key: str, value, unit: str) -> float:
        """A finite, nonzero number in ``unit`` (an amplitude)."""
        self.number(key, value, unit)
        if value == 0:
            raise self.fail(key, value, f"must be a nonzero number{_unit(unit)} (an amplitude)")
        return float(value)

    def tolerance(self, key: str, value, high: float) -> float:
        """A relative tolerance in (0, high]."""
        if not (_is_number(value) and 0 < value <= high):
            raise self.fail(key, value, f"must be a number in (0, {high:g}] (relative); "
                                        f"valid range (0, {high:g}]")
        return float(value)

    def text(self, key: str, value, choices=None) -> str:
        """A string (one of ``choices`` if given)."""
        if not isinstance(value, str) or (choices is not None and value not in choices):
            valid = ("must be a string" if choices is None
                     else f"must be one of {', '.join(repr(c) for c in choices)}")
            raise self.fail(key, value, valid)
        return value

    def names(self, key: str, value) -> list[str]:
        """Edge names: one string or a list of strings."""
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
            raise self.fail(key, value, "must be a list of edge names, e.g. [\"left\", \"right\"]")
        return value

    def point(self, key: str, value) -> tuple[float, float]:
        """A point ``[x, y]`` in m."""
        if not (isinstance(value, list) and len(value) == 2
                and all(_is_number(c) for c in value)):
            raise self.fail(key, value, "must be a point [x, y] of finite numbers in m")
        return float(value[0]), float(value[1])

    def points(self, key: str, value) -> list[tuple[float, float]]:
        """A non-empty list of points ``[[x, y], ...]`` in m."""
        if not isinstance(value, list) or not value:
            raise self.fail(key, value, "must be a list of points [[x, y], ...] in m")
        return [self.point(f"{key}[{i}]", v) for i, v in enumerate(value)]

    @staticmethod
    def key_of(name: str) -> str:
        """The ``section.key`` of the sweepable parameter ``name``."""
        return f"{SWEEPABLE[name].section}.{FILE_KEY if name == 'mesh' else name}"

    def describe(self, name: str) -> str:
        """What the sweepable key ``name`` takes, for a missing-key message."""
        s = SWEEPABLE[name]
        if name in ("model", "rarefaction"):
            choices = MODELS if name == "model" else RAREFACTIONS
            what = f"one of {', '.join(repr(m) for m in choices)}"
        elif name == "mesh":
            what = "a file name"
        else:
            kind = "an integer" if name == "elements" else "a number"
            if s.high is not None:
                what = f"{kind} in ({s.low:g}, {s.high:g})"
            else:
                what = f"{kind} {'>' if s.open_low else '>='} {s.low:g}{_unit(s.unit)}"
        return f"{s.meaning}: {what}, or a list of them to sweep"

    def sweepable(self, name: str, value) -> list:
        """The values of a sweepable key, each checked."""
        s = SWEEPABLE[name]
        key = self.key_of(name)
        values = value if isinstance(value, list) else [value]
        if not values:
            raise self.fail(key, value, "give one value or a non-empty list of values")
        out = []
        for i, v in enumerate(values):
            at = key if not isinstance(value, list) else f"{key}[{i}]"
            if name in ("model", "rarefaction"):
                out.append(self.text(at, v, MODELS if name == "model" else RAREFACTIONS))
            elif name == "mesh":
                out.append(self.text(at, v))
            else:
                out.append(self.number(at, v, s.unit, s.low, s.open_low,
                                       integer=(name == "elements"), high=s.high))
        if len(set(map(repr, out))) != len(out):
            raise self.fail(key, value, "the values of a swept key must differ")
        return out
