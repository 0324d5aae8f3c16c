r"""Acoustic noise: sound pressure levels per one-third octave band and the pressure PSD.

A band level :math:`L` (dB re :math:`p_{ref}` = 20 uPa) is the band's mean square pressure
:math:`p^2 = p_{ref}^2 10^{L/10}` (Pa^2). The bands are IEC 61260 base-10 one-third octaves:
centre :math:`f_m = 1000 \cdot 10^{x/10}` Hz (x integer; the nominal 31.5, 40, 50, 63, ...
label them), edges :math:`f_m 10^{\pm 1/20}`, so neighbouring bands share an edge.

The PSD is taken constant within each band, :math:`S = p^2 / (f_{hi} - f_{lo})` (Pa^2/Hz),
zero outside the table. A band table carries one number per band, its mean square; the
constant PSD reproduces every band level and the overall level exactly, and it is what an
analyser's band filter reports. A smooth interpolant through the band centres would move
energy between bands (changing the levels it was made from) unless constrained; its
smoothness buys nothing for a response whose peaks are far narrower than a band. The band
edges are breakpoints of the adaptive sampling, so the discontinuities cost no accuracy.

The overall level is :math:`OASPL = 10 \log_{10} \sum_b 10^{L_b/10}` dB.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import warn_validity
from .spectra import check_frequency_points, check_table

__all__ = ["P_REF", "band_centre", "BandSpectrum", "EXAMPLE_FAIRING_140DB", "MAX_SPL_DB",
           "LINEAR_SPL_DB"]

#: Reference pressure of the sound pressure level, Pa.
P_REF = 20e-6
#: The largest band level taken, dB re 20 uPa (an rms pressure of 2e10 Pa; far above it the
#: mean squares overflow).
MAX_SPL_DB = 300.0
#: Above this band level (dB re 20 uPa, an rms pressure of 1 atm) the acoustic pressure is not
#: small against the ambient one: linear acoustics, and the narrow-gap model, do not apply.
LINEAR_SPL_DB = 194.0
#: Half a one-third octave band on a log10 axis: edges are f_m * 10**(+-HALF_BAND).
HALF_BAND = 1.0 / 20.0


def band_centre(nominal_hz) -> np.ndarray:
    """The exact IEC 61260 base-10 centre frequencies (Hz) of the one-third octave bands
    labelled ``nominal_hz`` (e.g. 31.5 -> 31.62, 1000 -> 1000).

    Raises
    ------
    ValueError
        A frequency more than 3 % from every exact centre (not a one-third octave label).
    """
    f, _ = check_table(np.atleast_1d(nominal_hz), np.zeros(np.size(nominal_hz)),
                       "centre_hz", "Hz", positive=False)
    x = np.round(10.0 * np.log10(f / 1000.0))
    exact = 1000.0 * 10.0 ** (x / 10.0)
    off = np.flatnonzero(np.abs(f / exact - 1.0) > 0.03)
    if off.size:
        i = off[0]
        raise ValueError(f"centre_hz[{i}] = {float(f[i])!r} Hz is not a one-third octave band "
                         f"centre (nearest: {exact[i]:.4g} Hz; valid: within 3 % of 1000 * "
                         "10**(x/10), x integer)")
    return exact


@dataclass(frozen=True)
class BandSpectrum:
    """Sound pressure levels per one-third octave band and the pressure PSD they define.

    Parameters
    ----------
    centre_hz : array_like
        Band centres (Hz): nominal labels (31.5, 40, 50, ...) or exact base-10 centres,
        strictly increasing, at least one; bands may be left out (zero PSD there).
    spl_db : array_like
        Band levels, dB re 20 uPa, finite and at most :data:`MAX_SPL_DB` (300 dB); a level
        above :data:`LINEAR_SPL_DB` (194 dB, 1 atm rms) warns: the linear model does not
        apply.
    name, source : str
        A label, and where the levels come from.

    Examples
    --------
    >>> from skfem_narrowgap.launch.bands import BandSpectrum
    >>> s = BandSpectrum([100, 125, 160], [130.0, 130.0, 130.0])
    >>> print(f"{s.oaspl:.2f} dB, {s.psd(110.0):.1f} Pa^2/Hz")
    134.77 dB, 173.3 Pa^2/Hz
    """

    centre_hz: np.ndarray
    spl_db: np.ndarray
    name: str = "SPL"
    source: str = ""

    #: Unit of the input quantity (the transfer functions are per Pa).
    unit = "Pa"

    def __post_init__(self) -> None:
        _, spl = check_table(np.atleast_1d(self.centre_hz), np.atleast_1d(self.spl_db),
                             "spl_db", "dB re 20 uPa", positive=False)
        loud = np.flatnonzero(spl > MAX_SPL_DB)
        if loud.size:
            k = int(loud[0])
            raise ValueError(f"spl_db[{k}] = {float(spl[k])!r} dB re 20 uPa is not valid: a "
                             f"band level is at most {MAX_SPL_DB:g} dB (valid range (-inf, "
                             f"{MAX_SPL_DB:g}] dB; 194 dB is an rms pressure of 1 atm)")
        if np.any(spl > LINEAR_SPL_DB):
            k = int(np.argmax(spl))
            warn_validity(f"band level spl_db[{k}] = {float(spl[k]):.4g} dB exceeds "
                          f"{LINEAR_SPL_DB:g} dB re 20 uPa (rms pressure "
                          f"{P_REF * 10 ** (float(spl[k]) / 20):.3g} Pa, more than 1 atm): "
                          "the acoustic pressure is not small against the ambient one, "
                          "linear acoustics does not apply", stacklevel=4)
        centres = band_centre(self.centre_hz)
        twice = np.flatnonzero(np.diff(centres) <= 0)
        if twice.size:
            k = int(twice[0])
            given = np.atleast_1d(np.asarray(self.centre_hz, dtype=float))
            raise ValueError(f"centre_hz[{k}] = {given[k]:g} and centre_hz[{k + 1}] = "
                             f"{given[k + 1]:g} Hz "
                             f"are the same one-third octave band ({centres[k]:.6g} Hz): "
                             "give each band once, in increasing order")
        object.__setattr__(self, "centre_hz", centres)
        object.__setattr__(self, "spl_db", spl)

    @property
    def lower_hz(self) -> np.ndarray:
        """Lower band edges, Hz."""
        return self.centre_hz * 10.0 ** -HALF_BAND

    @property
    def upper_hz(self) -> np.ndarray:
        """Upper band edges, Hz."""
        return self.centre_hz * 10.0 ** HALF_BAND

    @property
    def mean_squares(self) -> np.ndarray:
        """Each band's mean square pressure, Pa^2."""
        return P_REF**2 * 10.0 ** (self.spl_db / 10.0)

    @property
    def levels_psd(self) -> np.ndarray:
        """The constant PSD of each band, Pa^2/Hz."""
        return self.mean_squares / (self.upper_hz - self.lower_hz)

    def psd(self, frequency_hz) -> np.ndarray:
        """The pressure PSD (Pa^2/Hz) at ``frequency_hz`` (Hz): the band's constant value in
        ``[lower, upper)``, zero outside every band; NaN, inf and negative frequencies
        raise ``ValueError``."""
        f = check_frequency_points(frequency_hz)
        i = np.clip(np.searchsorted(self.lower_hz, f, side="right") - 1, 0,
                    self.centre_hz.size - 1)
        inside = (f >= self.lower_hz[i]) & (f < self.upper_hz[i])
        return np.where(inside, self.levels_psd[i], 0.0)

    @property
    def breakpoints(self) -> np.ndarray:
        """The band edges (Hz): the PSD jumps there."""
        return np.unique(np.concatenate([self.lower_hz, self.upper_hz]))

    @property
    def band(self) -> tuple[float, float]:
        """The frequency range (Hz) where the PSD is nonzero."""
        return float(self.lower_hz[0]), float(self.upper_hz[-1])

    @property
    def oaspl(self) -> float:
        """Overall sound pressure level, dB re 20 uPa."""
        return float(10.0 * np.log10(np.sum(10.0 ** (self.spl_db / 10.0))))

    @property
    def rms(self) -> float:
        """Overall rms pressure, Pa."""
        return float(np.sqrt(self.mean_squares.sum()))

    def scaled_to(self, oaspl_db: float, name: str | None = None) -> BandSpectrum:
        """The same shape shifted to the overall level ``oaspl_db`` (dB re 20 uPa)."""
        if isinstance(oaspl_db, bool) or not isinstance(oaspl_db, int | float) \
                or not math.isfinite(oaspl_db):
            raise ValueError(f"oaspl_db must be a finite level in dB re 20 uPa, got "
                             f"{oaspl_db!r}")
        return BandSpectrum(self.centre_hz, self.spl_db + (oaspl_db - self.oaspl),
                            name=name or f"{self.name} at {oaspl_db:g} dB", source=self.source)

    def __repr__(self) -> str:
        return (f"BandSpectrum({self.name!r}, OASPL {self.oaspl:.1f} dB, {self.centre_hz.size} "
                f"bands {self.centre_hz[0]:.4g} - {self.centre_hz[-1]:.4g} Hz)")


_NOMINAL = [25, 31.5, 40, 50, 63, 80, 100, 125, 160, 200, 250, 315, 400, 500, 630, 800, 1000,
            1250, 1600, 2000, 2500, 3150, 4000, 5000, 6300, 8000, 10000]
#: relative band levels (dB) of the example: rising 2 dB per band to a plateau over
#: 100 - 250 Hz, then falling 1 dB per band to 1 kHz and 2 dB per band above
_SHAPE = [-14, -12, -10, -8, -6, -4, -2, 0, 0, 0, 0, -1, -2, -3, -4, -5, -6, -8, -10, -12,
          -14, -16, -18, -20, -22, -24, -26]

#: An example launch acoustic spectrum, 25 Hz - 10 kHz one-third octaves at 140.0 dB OASPL.
#: Synthetic, not a launcher's published spectrum: shaped like fairing spectra of the user's
#: manuals (a maximum over the 100 - 250 Hz bands, a slow roll-off above), then shifted to
#: OASPL = 140.0 dB exactly.
EXAMPLE_FAIRING_140DB = BandSpectrum(
    _NOMINAL, np.array(_SHAPE, dtype=float), name="example fairing",
    source="synthetic shape (plateau 100-250 Hz), scaled to 140 dB OASPL",
).scaled_to(140.0, name="example fairing, 140 dB OASPL")
