r"""Base random vibration: an acceleration spectral density (ASD) table as launcher manuals and
GEVS write it.

The table gives the ASD :math:`A_i` (g^2/Hz, g = 9.80665 m/s^2) at breakpoints :math:`f_i`
(Hz); between two breakpoints the ASD is a straight line on log-log axes,

.. math::

    A(f) = A_i (f / f_i)^{b_i}, \qquad b_i = \frac{\ln(A_{i+1}/A_i)}{\ln(f_{i+1}/f_i)},

and zero outside :math:`[f_0, f_{n-1}]`. A slope of :math:`s` dB/oct is :math:`b = s / (10
\log_{10} 2)` (+3 dB/oct: the ASD doubles per octave). The mean square of one segment is exact,

.. math::

    \int_{f_i}^{f_{i+1}} A\,df = A_i f_i \ln r\; \frac{e^{(b_i+1)\ln r} - 1}{(b_i+1)\ln r},
    \qquad r = f_{i+1}/f_i,

which is :math:`A_i f_i \ln r` for the slope :math:`b_i = -1` (-3.01 dB/oct); the fraction
is ``scipy.special.exprel``, so slopes near -1 lose no digits. The overall level is
:math:`G_{rms} = \sqrt{\sum_i \int A\,df}` (g).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.special import exprel

from .._checks import as_number_array

__all__ = ["G0", "DB_PER_OCTAVE", "AccelerationSpectrum", "GEVS_COMPONENT_QUALIFICATION",
           "check_frequency_points",
           "check_table"]

#: Standard gravity (m/s^2): 1 g of the ASD tables.
G0 = 9.80665
#: dB per octave of a log-log slope of 1 (a factor 2 in frequency): 10 log10(2) = 3.0103.
DB_PER_OCTAVE = 10.0 * math.log10(2.0)

_SLOPE = re.compile(r"^\s*([+-]?\d+(?:\.\d*)?|[+-]?\.\d+)\s*dB\s*/\s*oct(?:ave)?\s*$", re.I)


def check_table(frequency_hz, values, name: str, unit: str, *, positive: bool = True
                ) -> tuple[np.ndarray, np.ndarray]:
    """Check a spectrum table and return it as two float arrays.

    ``frequency_hz`` must be a 1-D array of at least two (one for a band table, ``positive``
    False) finite frequencies > 0, strictly increasing; ``values`` (``name``, in ``unit``) of
    the same length, finite, and > 0 (``positive``) or any real number (levels in dB).

    Raises
    ------
    TypeError
        A string, bool or None in either array.
    ValueError
        Naming the parameter, the offending entry and the valid range.
    """
    f = np.asarray(as_number_array("frequency_hz", frequency_hz), dtype=float) \
        if not np.iscomplexobj(np.asarray(frequency_hz)) else None
    v = as_number_array(name, values)
    if f is None or np.iscomplexobj(v):
        raise ValueError(f"frequency_hz and {name} must be real")
    v = np.asarray(v, dtype=float)
    least = 2 if positive else 1
    if f.ndim != 1 or f.size < least:
        raise ValueError(f"frequency_hz must be a 1-D table of at least {least} frequencies "
                         f"(Hz), got shape {f.shape}")
    if v.shape != f.shape:
        raise ValueError(f"{name} must have one value per frequency ({f.size}), got shape "
                         f"{v.shape}")
    for arr, what, u in ((f, "frequency_hz", "Hz"), (v, name, unit)):
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise ValueError(f"{what}[{bad[0]}] = {float(arr[bad[0]])!r} is not finite; every "
                             f"entry must be a finite number ({u})")
    bad = np.flatnonzero(f <= 0)
    if bad.size:
        raise ValueError(f"frequency_hz[{bad[0]}] = {float(f[bad[0]])!r} Hz: frequencies must "
                         "be > 0 (valid range: (0, inf))")
    steps = np.flatnonzero(np.diff(f) <= 0)
    if steps.size:
        i = steps[0]
        raise ValueError(f"frequency_hz must be strictly increasing: frequency_hz[{i + 1}] = "
                         f"{float(f[i + 1])!r} Hz follows frequency_hz[{i}] = {float(f[i])!r} Hz")
    if positive:
        bad = np.flatnonzero(v <= 0)
        if bad.size:
            raise ValueError(f"{name}[{bad[0]}] = {float(v[bad[0]])!r} {unit}: a spectral density "
                             f"must be > 0 at every breakpoint (valid range: (0, inf); "
                             "log-log interpolation needs positive values)")
    return f, v


def check_frequency_points(frequency_hz, name: str = "frequency_hz") -> np.ndarray:
    """The frequencies (Hz) at which a spectrum is evaluated, as a float array: real, finite
    and >= 0 (``TypeError`` for strings and bools; ``ValueError`` naming the first bad
    entry). A NaN is refused: it would read as "outside the table" and give zero."""
    v = as_number_array(name, frequency_hz)
    if np.iscomplexobj(v):
        raise ValueError(f"{name} must be real (Hz), got {frequency_hz!r}")
    f = np.asarray(v, dtype=float)
    bad = np.flatnonzero(~np.isfinite(f) | (f < 0))
    if bad.size:
        at = name if f.ndim == 0 else f"{name}[{bad[0]}]"
        raise ValueError(f"{at} = {float(f.flat[bad[0]])!r} Hz is not valid: a frequency is a "
                         f"finite number >= 0 Hz (valid range [0, inf) Hz)")
    return f


def _slope_db(text: str, name: str) -> float:
    """``"+6 dB/oct"`` -> 6.0."""
    m = _SLOPE.match(text)
    if not m:
        raise ValueError(f"{name} must be a level in g^2/Hz or a slope such as '+6 dB/oct', "
                         f"got {text!r}")
    return float(m.group(1))


@dataclass(frozen=True)
class AccelerationSpectrum:
    """A base acceleration spectral density table: log-log interpolation, zero outside.

    Parameters
    ----------
    frequency_hz : array_like
        Breakpoints (Hz), strictly increasing, > 0, at least two.
    asd_g2_hz : array_like
        The ASD at the breakpoints, g^2/Hz (g = :data:`G0`), > 0.
    name : str
        A label for tables and plots.
    source : str
        Where the levels come from.

    Examples
    --------
    >>> from skfem_narrowgap.launch.spectra import GEVS_COMPONENT_QUALIFICATION as gevs
    >>> print(f"{gevs.grms:.2f} g rms")
    14.14 g rms
    >>> print(f"{gevs.asd(400.0):.3f} g^2/Hz, {gevs.asd(3000.0):.1f} outside")
    0.160 g^2/Hz, 0.0 outside
    """

    frequency_hz: np.ndarray
    asd_g2_hz: np.ndarray
    name: str = "ASD"
    source: str = ""
    slopes: np.ndarray = field(init=False, repr=False, compare=False)

    #: Unit of the input quantity whose spectrum :meth:`psd` gives (the transfer functions
    #: of a random response are per unit of it).
    unit = "m/s^2"

    def __post_init__(self) -> None:
        f, a = check_table(self.frequency_hz, self.asd_g2_hz, "asd_g2_hz", "g^2/Hz")
        object.__setattr__(self, "frequency_hz", f)
        object.__setattr__(self, "asd_g2_hz", a)
        object.__setattr__(self, "slopes", np.log(a[1:] / a[:-1]) / np.log(f[1:] / f[:-1]))

    @classmethod
    def from_segments(cls, segments: Sequence[tuple[float, float, float | str]], *,
                      name: str = "ASD", source: str = "") -> AccelerationSpectrum:
        """A spectrum written as a launcher manual writes it, one row per frequency band.

        Parameters
        ----------
        segments : sequence of (f_low_hz, f_high_hz, value)
            Contiguous bands (each ``f_low`` the previous ``f_high``). ``value`` is a level
            (g^2/Hz, flat over the band) or a slope string such as ``"+6 dB/oct"``. A slope
            runs from the level of its neighbouring flat band: from the left one if there is
            one, else back from the right one. A slope between two flat bands must join them
            to within 0.5 dB (manuals round); the breakpoints are then the flat levels.
        name, source : str
            As for the class.

        Examples
        --------
        >>> from skfem_narrowgap.launch.spectra import AccelerationSpectrum
        >>> asd = AccelerationSpectrum.from_segments(
        ...     [(20, 50, "+6 dB/oct"), (50, 800, 0.16), (800, 2000, "-6 dB/oct")])
        >>> print(np.round(asd.asd_g2_hz, 4), f"{asd.grms:.2f} g")
        [0.0258 0.16   0.16   0.0258] 14.12 g
        """
        rows = list(segments)
        if not rows:
            raise ValueError("segments must hold at least one band (f_low_hz, f_high_hz, "
                             "value), got an empty table")
        edges, kinds = [], []
        for k, row in enumerate(rows):
            if not isinstance(row, Sequence) or isinstance(row, str) or len(row) != 3:
                raise ValueError(f"segments[{k}] must be (f_low_hz, f_high_hz, value), got "
                                 f"{row!r}")
            lo, hi, val = row
            if k and lo != edges[-1]:
                raise ValueError(f"segments[{k}] starts at {lo!r} Hz but segments[{k - 1}] "
                                 f"ends at {edges[-1]!r} Hz: bands must be contiguous")
            if not k:
                edges.append(lo)
            edges.append(hi)
            if isinstance(val, str):
                kinds.append(("slope", _slope_db(val, f"segments[{k}] value") / DB_PER_OCTAVE))
            else:
                kinds.append(("level", val))
        f, _ = check_table(edges, np.ones(len(edges)), "edges", "")
        flats = [k for k, (kind, _) in enumerate(kinds) if kind == "level"]
        if not flats:
            raise ValueError("segments need at least one flat level (g^2/Hz) to anchor the "
                             f"slopes, got only slopes: {rows!r}")
        _, levels = check_table(f[[k for k in flats]], [kinds[k][1] for k in flats],
                                "segments level", "g^2/Hz", positive=False)
        bad = np.flatnonzero(levels <= 0)
        if bad.size:
            raise ValueError(f"segments[{flats[bad[0]]}] level = {float(levels[bad[0]])!r} g^2/Hz "
                             "must be > 0 (valid range: (0, inf))")
        a = np.full(f.size, np.nan)
        for k, lev in zip(flats, levels, strict=True):
            if np.isfinite(a[k]) and abs(10 * np.log10(lev / a[k])) > 0.5:
                raise ValueError(
                    f"segments[{k - 1}] and segments[{k}] are flat at {a[k]:.4g} and "
                    f"{lev:.4g} g^2/Hz, meeting at {f[k]:g} Hz: a log-log table cannot jump "
                    "(more than 0.5 dB apart); put a slope (e.g. '+6 dB/oct') between them")
            a[k] = a[k + 1] = lev
        for k, (kind, b) in enumerate(kinds):  # slopes running right from a known level
            if kind == "slope" and np.isfinite(a[k]):
                end = a[k] * (f[k + 1] / f[k]) ** b
                if np.isfinite(a[k + 1]) and abs(10 * np.log10(end / a[k + 1])) > 0.5:
                    raise ValueError(
                        f"segments[{k}]: {b * DB_PER_OCTAVE:+g} dB/oct from {a[k]:.4g} g^2/Hz "
                        f"at {f[k]:g} Hz reaches {end:.4g} g^2/Hz at {f[k + 1]:g} Hz, but "
                        f"the next band is {a[k + 1]:.4g} g^2/Hz (more than 0.5 dB apart)")
                if not np.isfinite(a[k + 1]):
                    a[k + 1] = end
        for k in range(len(kinds) - 1, -1, -1):  # slopes before the first flat band
            kind, b = kinds[k]
            if kind == "slope" and not np.isfinite(a[k]):
                a[k] = a[k + 1] / (f[k + 1] / f[k]) ** b
        return cls(f, a, name=name, source=source)

    def asd(self, frequency_hz) -> np.ndarray:
        """The ASD (g^2/Hz) at ``frequency_hz`` (Hz): log-log interpolation, zero outside
        the table (the end breakpoints included); NaN, inf and negative frequencies raise
        ``ValueError``."""
        f = check_frequency_points(frequency_hz)
        fb, a = self.frequency_hz, self.asd_g2_hz
        i = np.clip(np.searchsorted(fb, f, side="right") - 1, 0, fb.size - 2)
        inside = (f >= fb[0]) & (f <= fb[-1])
        with np.errstate(divide="ignore", invalid="ignore"):
            val = a[i] * (np.where(inside, f, fb[i]) / fb[i]) ** self.slopes[i]
        return np.where(inside, val, 0.0)

    def psd(self, frequency_hz) -> np.ndarray:
        """The acceleration PSD in (m/s^2)^2/Hz: :meth:`asd` times ``G0**2``."""
        return self.asd(frequency_hz) * G0**2

    @property
    def breakpoints(self) -> np.ndarray:
        """Frequencies (Hz) where the PSD has a kink: the table's."""
        return self.frequency_hz.copy()

    @property
    def band(self) -> tuple[float, float]:
        """The frequency range (Hz) where the PSD is nonzero."""
        return float(self.frequency_hz[0]), float(self.frequency_hz[-1])

    @property
    def segment_mean_squares(self) -> np.ndarray:
        """The exact mean square of each log-log segment, g^2 (module docstring)."""
        f, a = self.frequency_hz, self.asd_g2_hz
        lr = np.log(f[1:] / f[:-1])
        return a[:-1] * f[:-1] * lr * exprel((self.slopes + 1.0) * lr)

    @property
    def grms(self) -> float:
        """The overall level, g rms: the square root of the exact integral of the ASD."""
        return float(np.sqrt(self.segment_mean_squares.sum()))

    @property
    def rms(self) -> float:
        """The overall level in m/s^2 rms (:attr:`grms` times ``G0``)."""
        return self.grms * G0

    def scaled(self, db: float, name: str | None = None) -> AccelerationSpectrum:
        """The same shape ``db`` decibels up (``10**(db/10)`` on the ASD; e.g. -3 dB from a
        qualification to an acceptance level)."""
        if isinstance(db, bool) or not isinstance(db, int | float) or not math.isfinite(db):
            raise ValueError(f"db must be a finite number of decibels, got {db!r}")
        return AccelerationSpectrum(self.frequency_hz, self.asd_g2_hz * 10 ** (db / 10),
                                    name=name or f"{self.name} {db:+g} dB", source=self.source)

    def __repr__(self) -> str:
        rows = ", ".join(f"{f:g} Hz: {a:.4g}" for f, a in zip(self.frequency_hz,
                                                              self.asd_g2_hz, strict=True))
        return f"AccelerationSpectrum({self.name!r}, {self.grms:.3g} g rms; {rows} g^2/Hz)"


#: GEVS generalized random vibration test levels for components (qualification), as
#: NASA GSFC-STD-7000 (GEVS) tabulates them: 20 Hz 0.026 g^2/Hz, 20-50 Hz +6 dB/oct, 50-800
#: Hz 0.16 g^2/Hz, 800-2000 Hz -6 dB/oct, 2000 Hz 0.026 g^2/Hz, overall 14.1 g rms. The
#: breakpoints are the tabulated levels (the slopes are then +-5.97 dB/oct).
GEVS_COMPONENT_QUALIFICATION = AccelerationSpectrum(
    [20.0, 50.0, 800.0, 2000.0], [0.026, 0.16, 0.16, 0.026],
    name="GEVS component qualification",
    source="NASA GSFC-STD-7000 (GEVS), generalized random vibration test levels, components, "
           "qualification (14.1 g rms)")
