r"""Random response from transfer functions: PSDs and RMS values under a random input.

For an input of PSD :math:`S(f)` (e.g. base acceleration, (m/s^2)^2/Hz, or a pressure, Pa^2/Hz)
and a transfer function :math:`H(f)` per unit input (``exp(i omega t)``), the response PSD
is :math:`S |H|^2` and the RMS :math:`\sqrt{\int S |H|^2 df}`. Derived quantities are formed
from the complex transfer functions before squaring:

* velocity :math:`i\omega H`, acceleration :math:`-\omega^2 H` of a displacement output;
* the relative displacement :math:`H_a - H_b` of two outputs at the same points (the closure
  of the gap between two panels: its 3-sigma value against the gap width).

An input made of uncorrelated components (a diffuse acoustic field as plane waves,
:mod:`~skfem_narrowgap.launch.acoustic_loads`) gives transfer arrays with a last axis over the
components, each scaled by the square root of its weight: the response PSD is
:math:`S \sum_q |H_q|^2`. The integral is adaptive (:mod:`~skfem_narrowgap.launch.sampling`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from .._checks import as_number_array, check_in_range, check_positive
from ..solvers.progress import ProgressLike
from ..solvers.threads import solver_threads
from .random_result import RandomResponse
from .sampling import UnboundedResponseError, integrate_adaptive

__all__ = ["random_response"]

_ORDER_NAME = {0: "", 1: " velocity", 2: " acceleration"}
_ORDER_UNIT = {0: "", 1: "/s", 2: "/s^2"}


def _check_band(spectrum, band) -> tuple[float, float]:
    full = tuple(float(x) for x in spectrum.band)
    if band is None:
        return full
    b = np.asarray(check_positive("band", np.asarray(band, dtype=float), "Hz"), dtype=float)
    if b.shape != (2,) or not b[0] < b[1]:
        raise ValueError(f"band must be (low, high) in Hz with 0 < low < high, got {band!r}")
    lo, hi = max(b[0], full[0]), min(b[1], full[1])
    if not lo < hi:
        raise ValueError(f"band {band!r} Hz does not overlap the spectrum's range {full} Hz")
    return float(lo), float(hi)


def _names(keys: Sequence, what: str, known) -> list[str]:
    keys = [keys] if isinstance(keys, str) else list(keys)
    bad = [k for k in keys if k not in known]
    if bad:
        raise ValueError(f"{what}: {bad!r} not among the transfer outputs {sorted(known)!r}")
    return keys


def random_response(transfer: Callable[[np.ndarray], Mapping[str, np.ndarray]], spectrum, *,
                    band: tuple[float, float] | None = None,
                    outputs: Sequence[str] | None = None, velocity: Sequence[str] = (),
                    acceleration: Sequence[str] = (),
                    relative: Mapping[str, tuple[str, str]] | None = None,
                    gap_widths: Mapping[str, float] | None = None,
                    units: Mapping[str, str] | None = None, tol: float = 1e-3,
                    relative_floor: float = 1e-9,
                    points_per_decade: int = 24, max_samples: int = 20000,
                    progress: ProgressLike = None) -> RandomResponse:
    """PSDs and RMS values of the outputs of ``transfer`` under the random input ``spectrum``.

    Parameters
    ----------
    transfer : callable
        ``transfer(frequency_hz)``: an array (n_f,) of frequencies (Hz) in, a dict ``{output
        name: complex array (n_f, k)}`` out, the transfer functions per unit input (e.g. m per
        m/s^2 of base acceleration, Pa per Pa), or ``(n_f, k, m)`` for m uncorrelated input
        components (module docstring). Called once per pass of the adaptive sampling with
        the new frequencies only (a batch for a fast frequency sweep).
    spectrum : AccelerationSpectrum, BandSpectrum or similar
        The input: ``psd(f)`` (SI unit squared per Hz), ``band`` (Hz), ``breakpoints`` (Hz),
        ``unit`` and ``name``.
    band : (float, float), optional
        Integrate over this range only (Hz; within the spectrum's).
    outputs : sequence of str, optional
        Outputs whose displacement-like PSD and RMS are reported; default all.
    velocity, acceleration : sequence of str
        Outputs whose time derivative ``i omega H`` (named ``"<output> velocity"``) or
        second derivative ``-omega^2 H`` (``"<output> acceleration"``) is also reported.
    relative : dict, optional
        ``{name: (a, b)}``: the difference ``H_a - H_b`` of two outputs of the same shape (the
        displacement of a panel relative to its neighbour at the same points).
    gap_widths : dict, optional
        ``{relative name: gap width in m}``: report the 3-sigma closure against it.
    units : dict, optional
        Unit of each output (default ``"m"``).
    relative_floor : float
        A relative quantity is taken as zero at a frequency where ``|H_a - H_b|`` is below
        this fraction of ``max(|H_a|, |H_b|)``: the difference is round-off (or the error of a
        reduced model) there, e.g. between identical panels moving together, and would keep
        the sampling from converging. In [0, 1e-3].
    tol : float
        Target relative error of every RMS value, in [1e-8, 0.1].
    points_per_decade, max_samples, progress
        As for :func:`~skfem_narrowgap.launch.sampling.integrate_adaptive`.

    Returns
    -------
    RandomResponse
    """
    with solver_threads():
        lo, hi = _check_band(spectrum, band)
        check_in_range("relative_floor", relative_floor, 0.0, 1e-3)
        relative = dict(relative or {})
        gap_widths = dict(gap_widths or {})
        probe = _probed_outputs(transfer, lo, hi)
        quantities = _quantities(probe, outputs, velocity, acceleration, relative)
        _check_gap_widths(gap_widths, relative)
        units = dict(units or {})
        slices = np.cumsum([0] + [int(np.shape(probe[q[1]])[1]) for q in quantities])
        shapes = {k: v.shape[1] for k, v in probe.items()}
        res = integrate_adaptive(_response_factors(transfer, quantities, relative_floor,
                                                   shapes),
                                 spectrum.psd, (lo, hi), breakpoints=spectrum.breakpoints,
                                 tol=tol, points_per_decade=points_per_decade,
                                 max_samples=max_samples, progress=progress,
                                 label="random response")
        return _random_response_result(res, spectrum, quantities, slices, units, gap_widths,
                                       (lo, hi), tol)


def _probed_outputs(transfer: Callable, lo: float, hi: float) -> Mapping[str, np.ndarray]:
    """``transfer`` at the geometric middle of the band ``(lo, hi)`` (Hz): the outputs it
    returns and their shapes, or a TypeError if it returns no dict of arrays."""
    f = np.array([np.sqrt(lo * hi)])
    probe = transfer(f)
    if not isinstance(probe, Mapping) or not probe:
        raise TypeError(f"transfer must return a non-empty dict of arrays, got {probe!r}")
    return _checked_transfer(probe, f)


def _checked_transfer(tr: Mapping, f: np.ndarray, shapes: Mapping | None = None) -> dict:
    """The outputs of one call of ``transfer`` at ``f`` (Hz) as complex arrays, checked:
    numbers, shape (n_f, k) or (n_f, k, m) (k as at the first call, ``shapes``), finite. A
    non-finite value is an unbounded response (:class:`UnboundedResponseError`)."""
    out = {}
    for name, value in tr.items():
        y = np.asarray(as_number_array(f"transfer output {name!r}", value), dtype=complex)
        if y.ndim not in (2, 3) or y.shape[0] != f.size:
            raise ValueError(f"transfer output {name!r} must have shape (n_frequencies, k) "
                             f"= ({f.size}, k), or (n_frequencies, k, m) for m uncorrelated "
                             f"components, got shape {y.shape} for {f.size} frequencies")
        if shapes is not None and name in shapes and y.shape[1] != shapes[name]:
            raise ValueError(f"transfer output {name!r} changed its number of columns: "
                             f"{y.shape[1]} per frequency, {shapes[name]} at the first call "
                             f"(the components m may vary, the outputs k may not)")
        bad = np.argwhere(~np.isfinite(y))
        if bad.size:
            i = int(bad[0][0])
            raise UnboundedResponseError(
                f"transfer output {name!r} is not finite ({y[tuple(bad[0])]}) at f = "
                f"{float(f[i]):.6g} Hz: the response is unbounded there (an undamped "
                f"resonance); give the system damping", float(f[i]))
        out[name] = y
    return out


def _quantities(probe: Mapping[str, np.ndarray], outputs, velocity, acceleration,
                relative: dict) -> list[tuple[str, str, str | None, int]]:
    """The reported quantities ``(name, a, b, order)``: the transfer output ``a`` (minus
    ``b`` for a relative quantity, else None) times :math:`(i\\omega)^{order}`, in the order
    outputs, velocities, accelerations, relative quantities; the names checked against
    ``probe``."""
    known = set(probe)
    outputs = sorted(known) if outputs is None else _names(outputs, "outputs", known)
    quantities = [(name, name, None, 0) for name in outputs]
    quantities += [(f"{k}{_ORDER_NAME[1]}", k, None, 1)
                   for k in _names(velocity, "velocity", known)]
    quantities += [(f"{k}{_ORDER_NAME[2]}", k, None, 2)
                   for k in _names(acceleration, "acceleration", known)]
    for name, pair in relative.items():
        if not (isinstance(pair, tuple | list) and len(pair) == 2):
            raise ValueError(f"relative[{name!r}] must be a pair of output names (a, b), got "
                             f"{pair!r}")
        a, b = _names(pair, f"relative[{name!r}]", known)
        if np.shape(probe[a]) != np.shape(probe[b]):
            raise ValueError(f"relative[{name!r}]: outputs {a!r} and {b!r} have shapes "
                             f"{np.shape(probe[a])} and {np.shape(probe[b])}; they must be "
                             "at the same points")
        quantities.append((name, a, b, 0))
    return quantities


def _check_gap_widths(gap_widths: dict, relative: dict) -> None:
    """Every gap width names a relative quantity and is > 0 (m)."""
    for name, width in gap_widths.items():
        if name not in relative:
            raise ValueError(f"gap_widths: {name!r} is not a relative quantity (relative = "
                             f"{sorted(relative)!r})")
        check_positive(f"gap_widths[{name!r}]", width, "m")


def _response_factors(transfer: Callable, quantities: list, relative_floor: float,
                      shapes: Mapping) -> Callable[[np.ndarray], np.ndarray]:
    """The response function of :func:`~skfem_narrowgap.launch.sampling.integrate_adaptive`:
    frequencies (n_f,), Hz, in, the squared magnitudes :math:`\\omega^{2 order} \\sum_q |H_q|^2`
    of every quantity side by side (n_f, sum of k) out, a relative difference below
    ``relative_floor`` times the larger output set to zero; every call's outputs checked
    against their number of columns k at the first call (``shapes``)."""

    def factors(f: np.ndarray) -> np.ndarray:
        tr = transfer(f)
        if not isinstance(tr, Mapping):
            raise TypeError(f"transfer must return a dict of arrays, got {tr!r}")
        tr = _checked_transfer(tr, f, shapes)
        om = 2 * np.pi * f
        out = []
        for _, a, b, order in quantities:
            y = np.asarray(tr[a], dtype=complex)
            if b is not None:
                yb = np.asarray(tr[b], dtype=complex)
                scale = np.maximum(np.abs(y), np.abs(yb))
                y = y - yb
                y[np.abs(y) <= relative_floor * scale] = 0.0
            r = np.abs(y) ** 2
            r = r.sum(axis=2) if r.ndim == 3 else r
            out.append(r * (om**2)[:, None] ** order)
        return np.concatenate(out, axis=1)

    return factors


def _random_response_result(res, spectrum, quantities: list, slices: np.ndarray,
                            units: dict, gap_widths: dict, band: tuple[float, float],
                            tol: float) -> RandomResponse:
    """The adaptive integral ``res`` split back into the quantities (columns
    ``slices[i]:slices[i + 1]``): response PSDs (unit squared per Hz), RMS values and their
    estimated relative errors, with the units (default ``"m"``) and the input's description."""
    names = [q[0] for q in quantities]
    unit_of = {q[0]: units.get(q[1], "m") + _ORDER_UNIT[q[3]] for q in quantities}
    psd = {n: res.psd[:, None] * res.response[:, slices[i]:slices[i + 1]]
           for i, n in enumerate(names)}
    ms = {n: res.value[slices[i]:slices[i + 1]] for i, n in enumerate(names)}
    rel = res.rms_relative_error
    return RandomResponse(
        frequency_hz=res.frequency_hz, input_psd=res.psd, input_unit=spectrum.unit,
        input_name=getattr(spectrum, "name", type(spectrum).__name__), names=names,
        units=unit_of, psd=psd, rms={n: np.sqrt(v) for n, v in ms.items()},
        rms_error={n: rel[slices[i]:slices[i + 1]] for i, n in enumerate(names)},
        gap_widths={k: float(v) for k, v in gap_widths.items()}, band=band,
        batches=res.batches, converged=res.converged, tol=float(tol), seconds=res.seconds)
