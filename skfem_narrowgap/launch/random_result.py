"""The result of a random response: PSDs at the sampled frequencies, RMS values, gap closure.

SI units; PSDs in unit^2/Hz, RMS in the unit (one sigma of a zero-mean Gaussian response).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path

import numpy as np

from ..tables import format_table, jsonable, write_csv
from .spectra import G0

__all__ = ["RandomResponse", "psd_unit", "psd_unit_slug"]


def _slug(text: str) -> str:
    """``"gap 0"`` -> ``"gap_0"``, ``"F hold-down plate0"`` -> ``"f_hold_down_plate0"``,
    ``"w 1 - w 0"`` -> ``"w_1_w_0"``: column-name parts (lower case, words joined by ``_``)."""
    return re.sub(r"[^0-9a-z]+", "_", text.lower()).strip("_")


def psd_unit_slug(unit: str) -> str:
    """The unit of a PSD of a quantity in ``unit`` for a column name: ``"m"`` ->
    ``"m2_per_hz"``, ``"m/s^2"`` -> ``"m2_per_s4_per_hz"``, ``"N"`` -> ``"n2_per_hz"``,
    ``"g"`` -> ``"g2_per_hz"`` (the unit squared per Hz; a unit that is not products and
    quotients of integer powers keeps its letters, ``"..._2_per_hz"``)."""
    def squared(part: str) -> str:
        out = []
        for token in re.split(r"[\s*.·]+", part.strip()):
            base, _, power = token.partition("^")
            if not re.fullmatch(r"[A-Za-z]+", base) or not re.fullmatch(r"-?\d*", power):
                raise ValueError(token)
            out.append(f"{base.lower()}{2 * int(power or 1)}")
        return "_".join(out)

    try:
        parts = [squared(part) for part in unit.split("/")]
    except ValueError:
        parts = [f"{_slug(unit)}_2"]
    return "_per_".join([*parts, "hz"])


def psd_unit(unit: str) -> str:
    """The unit of a PSD of a quantity in ``unit``, for axes and legends: ``"m"`` ->
    ``"m^2/Hz"``, ``"m/s^2"`` -> ``"(m/s^2)^2/Hz"``."""
    return f"{unit}^2/Hz" if re.fullmatch(r"[A-Za-z]+", unit) else f"({unit})^2/Hz"


def _log_line(f: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A PSD line for log axes: an isolated zero between positive neighbours left out (the
    input of a band spectrum is zero at the exact band edge it is read at: the line runs
    on), longer runs of zeros drawn as gaps (NaN)."""
    pos = y > 0
    prev = np.concatenate([[False], pos[:-1]])
    nxt = np.concatenate([pos[1:], [False]])
    keep = pos | ~(prev & nxt)
    return f[keep], np.where(pos, y, np.nan)[keep]


@dataclass
class RandomResponse:
    """PSDs and RMS values of the outputs under a random input (``random_response``).

    Attributes
    ----------
    frequency_hz : ndarray, shape (n_f,)
        The frequencies the adaptive sampling used, increasing (Hz).
    input_psd : ndarray, shape (n_f,)
        The input PSD there (the square of ``input_unit`` per Hz).
    input_unit, input_name : str
        The input quantity's unit (``"m/s^2"``, ``"Pa"``) and the spectrum's name.
    names : list of str
        The quantities, in order: outputs, velocities, accelerations, relative quantities.
    units : dict
        Unit of each quantity (its PSD is in unit^2/Hz).
    psd : dict
        Per quantity an array (n_f, k): the response PSD at each point (unit^2/Hz).
    rms : dict
        Per quantity an array (k,): the RMS value (unit), the integral of the PSD over
        ``band`` (exact for the sampled rule, not the sum of the samples above).
    rms_error : dict
        Per quantity (k,): the estimated relative error of ``rms``.
    gap_widths : dict
        Relative quantity -> gap width (m), for :meth:`closure`.
    band : (float, float)
        The integration range, Hz.
    batches : int
        Calls of the transfer function (passes of the sampling).
    converged : bool
        Every RMS reached ``tol``.
    tol : float
        The target relative error of every RMS (estimated; ``rms_error`` holds the estimate
        reached). Why the default is 1e-3 and what it costs:
        :func:`~skfem_narrowgap.launch.sampling.integrate_adaptive`.
    seconds : float
        Wall time, s.
    """

    frequency_hz: np.ndarray
    input_psd: np.ndarray
    input_unit: str
    input_name: str
    names: list[str]
    units: dict[str, str]
    psd: dict[str, np.ndarray]
    rms: dict[str, np.ndarray]
    rms_error: dict[str, np.ndarray]
    gap_widths: dict[str, float] = field(default_factory=dict)
    band: tuple[float, float] = (0.0, 0.0)
    batches: int = 0
    converged: bool = True
    tol: float = 1e-3
    seconds: float = 0.0

    def three_sigma(self, name: str) -> np.ndarray:
        """3 x the RMS of quantity ``name`` (its unit), per point."""
        return 3.0 * self._get(self.rms, name)

    def closure(self, name: str) -> np.ndarray:
        """The 3-sigma closure of gap ``name`` as a fraction of its width, per point (1: the
        panels touch at 3 sigma)."""
        if name not in self.gap_widths:
            raise ValueError(f"no gap width for {name!r}; gaps with a width: "
                             f"{sorted(self.gap_widths)!r}")
        return self.three_sigma(name) / self.gap_widths[name]

    def _get(self, table: dict, name: str) -> np.ndarray:
        if name not in table:
            raise ValueError(f"unknown quantity {name!r}; quantities: {self.names!r}")
        return table[name]

    @property
    def samples(self) -> int:
        """Number of frequencies sampled."""
        return int(np.size(self.frequency_hz))

    def __repr__(self) -> str:
        """A table: per quantity and point the RMS, 3 sigma, the estimated error, and for
        gaps the 3-sigma closure against the width."""
        head = (f"RandomResponse: {self.input_name} ({self.input_unit}), "
                f"{self.band[0]:.6g} - {self.band[1]:.6g} Hz, {self.samples} frequencies in "
                f"{self.batches} batches, {self.seconds:.3g} s"
                + ("" if self.converged else f"; NOT converged to tol = {self.tol:g}"))
        rows = []
        for n in self.names:
            for k, (r, e) in enumerate(zip(self.rms[n], self.rms_error[n], strict=True)):
                gap = (f"{100 * self.closure(n)[k]:.1f} % of {1e3 * self.gap_widths[n]:.3g} mm"
                       if n in self.gap_widths else "")
                rows.append((n, k, self.units[n], r, 3 * r, e, gap))
        table = format_table(["quantity", "point", "unit", "rms", "3 sigma", "est. rel. error",
                              "3-sigma closure"], rows,
                             ["s", "d", "s", ".4e", ".4e", ".1e", "s"], align="<>>>>><")
        return f"{head}\n{table}"

    def _input_column(self) -> tuple[str, np.ndarray]:
        """The input PSD's column: in g^2/Hz (g = 9.80665 m/s^2, the unit of launcher
        specifications) for an acceleration in m/s^2, else in its unit squared per Hz."""
        psd = np.asarray(self.input_psd, dtype=float)
        if self.input_unit == "m/s^2":
            return "input_psd_g2_per_hz", psd / G0**2
        return f"input_psd_{psd_unit_slug(self.input_unit)}", psd

    def _psd_columns(self) -> dict[str, np.ndarray]:
        name, values = self._input_column()
        cols = {"frequency_hz": np.asarray(self.frequency_hz, dtype=float), name: values}
        for n in self.names:
            u = psd_unit_slug(self.units[n])
            k_points = self.psd[n].shape[1]
            for k in range(k_points):
                at = f"_point{k}" if k_points > 1 else ""
                cols[f"psd_{_slug(n)}{at}_{u}"] = self.psd[n][:, k]
        return cols

    def to_csv(self, path: str | PathLike) -> Path:
        """Write the PSDs, one row per sampled frequency, to the CSV file ``path``.

        Columns: ``frequency_hz``; the input PSD, ``input_psd_g2_per_hz`` for a base
        acceleration (g^2/Hz, g = 9.80665 m/s^2, as launcher specifications give it; the
        other outputs keep SI units), else e.g. ``input_psd_pa2_per_hz``; per quantity
        ``psd_<quantity>_<unit>`` in the quantity's unit squared per Hz, e.g.
        ``psd_gap_0_m2_per_hz``, ``psd_a_0_m2_per_s4_per_hz``, ``psd_f_hold_down_plate0_n2_per_hz``
        (quantity lower case, words joined by ``_``), with ``_point<k>`` after the quantity
        when it has several points (``psd_w_0_point1_m2_per_hz``). Read back with
        ``numpy.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)``. The RMS values are in
        :meth:`to_dict`.
        """
        return write_csv(path, self._psd_columns())

    def to_dict(self) -> dict:
        """The result as plain, JSON-ready objects.

        Returns
        -------
        dict
            ``input_name``, ``input_unit``, ``band_hz`` (list), ``samples``, ``batches``,
            ``converged``, ``tol``, ``seconds``, ``frequency_hz`` (list), ``input_psd``
            (list), and ``quantities``: per name a dict with ``unit``, ``rms`` (list per
            point), ``three_sigma``, ``rms_relative_error``, ``psd`` (list over frequencies
            of lists over points, unit^2/Hz), and for a gap ``gap_width_m`` and
            ``closure_3sigma`` (fraction of the width). Non-finite numbers become None.
        """
        quantities = {}
        for n in self.names:
            q = {"unit": self.units[n], "rms": self.rms[n], "three_sigma": 3 * self.rms[n],
                 "rms_relative_error": self.rms_error[n], "psd": self.psd[n]}
            if n in self.gap_widths:
                q["gap_width_m"] = self.gap_widths[n]
                q["closure_3sigma"] = self.closure(n)
            quantities[n] = q
        return jsonable({
            "input_name": self.input_name, "input_unit": self.input_unit,
            "band_hz": list(self.band), "samples": self.samples, "batches": self.batches,
            "converged": self.converged, "tol": self.tol, "seconds": self.seconds,
            "frequency_hz": self.frequency_hz, "input_psd": self.input_psd,
            "quantities": quantities})

    def plot(self, names: Sequence[str] | None = None, ax=None, path: str | PathLike | None
             = None):
        """The response PSDs against frequency on log-log axes, one line per quantity and
        point; ``path`` (e.g. ``"psd.png"``) also saves the figure.

        The axis carries the PSD's unit (``PSD (m^2/Hz)``: a quantity's unit squared per Hz;
        quantities of different units name theirs in the legend), the legend each line's RMS
        with its unit (``gap 0: rms 0.000153 m``).

        Needs matplotlib (``pip install "skfem-narrowgap[figures]"``), imported here only.

        Returns
        -------
        matplotlib.figure.Figure
        """
        try:
            import matplotlib.pyplot as plt
        except ImportError as exc:
            raise ImportError('RandomResponse.plot needs matplotlib: pip install '
                              '"skfem-narrowgap[figures]"') from exc
        names = self.names if names is None else [names] if isinstance(names, str) \
            else list(names)
        for n in names:
            self._get(self.psd, n)
        n_lines = sum(self.psd[n].shape[1] for n in names)
        if ax is None:
            fig, ax = plt.subplots(figsize=(7, 4.8) if n_lines <= 6 else (11, 6),
                                   constrained_layout=True)
        else:
            fig = ax.figure
        f = np.asarray(self.frequency_hz)
        psd_units = {psd_unit(self.units[n]) for n in names}
        for n in names:
            k_points = self.psd[n].shape[1]
            for k in range(k_points):
                fk, y = _log_line(f, self.psd[n][:, k])
                at = f", point {k}" if k_points > 1 else ""
                per = f" [PSD in {psd_unit(self.units[n])}]" if len(psd_units) > 1 else ""
                ax.loglog(fk, y, label=f"{n}{at}: rms {self.rms[n][k]:.3g} {self.units[n]}"
                                      f"{per}")
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel(f"PSD ({psd_units.pop()})" if len(psd_units) == 1
                      else "PSD (each quantity's unit^2/Hz, in the legend)")
        ax.set_title(f"response PSD, {self.input_name}")
        if n_lines <= 6:
            ax.legend(fontsize="small")
        else:  # beside the axes: over them it hides the curves
            ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
        if path is not None:
            fig.savefig(path, dpi=120)
        return fig
