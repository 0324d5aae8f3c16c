"""Input validation shared by the public API: clear errors naming the parameter.

Every check raises ``TypeError`` naming the parameter for a value that is not a number or an
array of numbers -- a string such as ``"5"``, ``None``, a bool (``True``, ``np.True_``, a
boolean array or a list holding a bool) -- and ``ValueError`` naming the parameter, its value
and the valid range for a number out of range.
"""

from __future__ import annotations

import math
import numbers
import os
import warnings

import numpy as np

__all__ = [
    "check_positive",
    "check_nonnegative",
    "check_finite",
    "check_in_range",
    "as_number_array",
    "check_size",
    "max_size",
    "SizeLimitError",
    "ModelValidityWarning",
]

#: The default of :func:`max_size`: the largest number of study points, sweep frequencies or
#: mesh cells one call builds (``NARROWGAP_MAX_SIZE`` in the environment overrides it).
DEFAULT_MAX_SIZE = 100_000


class ModelValidityWarning(UserWarning):
    """A parameter lies outside the range where the narrow gap model is accurate."""


def _contains_bool(value, depth: int = 0) -> bool:
    """True if a (nested) list or tuple holds a bool: NumPy would silently make it 0 or 1."""
    if isinstance(value, (bool, np.bool_)):
        return True
    if isinstance(value, (list, tuple)) and depth < 32:
        return any(_contains_bool(v, depth + 1) for v in value)
    return False


def _as_array(name: str, value) -> np.ndarray:
    """``np.asarray(value)``; ``TypeError`` naming ``name`` unless it holds only numbers.

    Strings (``"5"``), bytes, ``None``, bools (``True``, ``np.True_``, boolean arrays, lists
    holding a bool) and objects are rejected: NumPy would turn ``True`` into 1 and a string
    would fail later with a message that does not name the parameter.
    """
    if value is None:
        raise TypeError(f"{name} must be a number, got None")
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be a number, not a string: got {value!r} "
                        "(convert it, e.g. float(value))")
    if _contains_bool(value):
        raise TypeError(f"{name} must be a number, not a bool: got {value!r}")
    try:
        arr = np.asarray(value)
    except Exception as exc:  # pragma: no cover - exotic input
        raise TypeError(f"{name} must be a number or array of numbers, got {value!r}") from exc
    if np.issubdtype(arr.dtype, np.bool_):
        raise TypeError(f"{name} must be a number, not a bool: got {value!r}")
    if arr.dtype == object or not np.issubdtype(arr.dtype, np.number):
        what = "a string" if arr.dtype.kind in "US" else f"dtype {arr.dtype}"
        raise TypeError(f"{name} must be a number or array of numbers, got {value!r} ({what})")
    return arr


def as_number_array(name: str, value) -> np.ndarray:
    """Return ``np.asarray(value)`` (real or complex); ``TypeError`` naming ``name`` for strings,
    bools, ``None`` and other non-numbers."""
    return _as_array(name, value)


def _real_scalar(value) -> float | None:
    """``float(value)`` for a plain real scalar (a Python or NumPy float, a Python int; not
    a bool), else None: the checks' fast path (they run inside solvers' inner loops, where
    the general path's NumPy calls cost 30-40 us each)."""
    t = type(value)
    if t is float or t is np.float64 or t is int:
        return float(value)
    return None


def check_finite(name: str, value):
    """Return ``value`` unchanged; raise ``ValueError`` if any entry is NaN or infinite."""
    v = _real_scalar(value)
    if v is not None and math.isfinite(v):
        return value
    arr = _as_array(name, value)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


def check_positive(name: str, value, unit: str = ""):
    """Return ``value``; raise ``ValueError`` unless every entry is finite, real and > 0."""
    v = _real_scalar(value)
    if v is not None and math.isfinite(v) and v > 0:
        return value
    arr = _as_array(name, value)
    u = f" {unit}" if unit else ""
    if np.iscomplexobj(arr):
        raise ValueError(f"{name} must be real, got {value!r}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite and > 0{u}, got {value!r}")
    if not np.all(arr > 0):
        raise ValueError(f"{name} must be > 0{u} (valid range: (0, inf)), got {value!r}")
    return value


def check_nonnegative(name: str, value, unit: str = ""):
    """Return ``value``; raise ``ValueError`` unless every entry is finite, real and >= 0."""
    v = _real_scalar(value)
    if v is not None and math.isfinite(v) and v >= 0:
        return value
    arr = _as_array(name, value)
    u = f" {unit}" if unit else ""
    if np.iscomplexobj(arr):
        raise ValueError(f"{name} must be real, got {value!r}")
    if not np.all(np.isfinite(arr)) or not np.all(arr >= 0):
        raise ValueError(
            f"{name} must be finite and >= 0{u} (valid range: [0, inf)), got {value!r}"
        )
    return value


def check_in_range(name: str, value, low, high, unit: str = "", closed: str = "both"):
    """Return ``value``; raise ``ValueError`` unless ``low <= value <= high`` (see ``closed``)."""
    v = _real_scalar(value)
    if v is not None and math.isfinite(v) \
            and (v >= low if closed in ("both", "left") else v > low) \
            and (v <= high if closed in ("both", "right") else v < high):
        return value
    arr = _as_array(name, value)
    u = f" {unit}" if unit else ""
    if np.iscomplexobj(arr) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    lo_ok = arr >= low if closed in ("both", "left") else arr > low
    hi_ok = arr <= high if closed in ("both", "right") else arr < high
    lb = "[" if closed in ("both", "left") else "("
    rb = "]" if closed in ("both", "right") else ")"
    if not (np.all(lo_ok) and np.all(hi_ok)):
        raise ValueError(f"{name} must lie in {lb}{low}, {high}{rb}{u}, got {value!r}")
    return value


def is_number(value) -> bool:
    """True for real or complex scalars (not bool)."""
    return isinstance(value, numbers.Number) and not isinstance(value, bool)


def warn_validity(message: str, stacklevel: int = 3) -> None:
    """Emit a :class:`ModelValidityWarning`."""
    warnings.warn(message, ModelValidityWarning, stacklevel=stacklevel)


class SizeLimitError(ValueError):
    """A study, sweep or mesh larger than :func:`max_size` (``NARROWGAP_MAX_SIZE``)."""


def max_size() -> int:
    """The largest number of study points, sweep frequencies or mesh cells one call builds:
    ``NARROWGAP_MAX_SIZE`` from the environment (read at every call), else 100 000."""
    text = os.environ.get("NARROWGAP_MAX_SIZE", "").strip()
    if not text:
        return DEFAULT_MAX_SIZE
    try:
        value = int(float(text))
    except ValueError:
        value = 0
    if value < 1:
        raise ValueError(f"NARROWGAP_MAX_SIZE must be a whole number >= 1, got {text!r}")
    return value


def check_size(name: str, count: int, what: str) -> int:
    """Return ``count``; raise :class:`SizeLimitError` naming ``name`` when it exceeds
    :func:`max_size`, before anything of that size is allocated.

    ``what`` says what is counted (``"points"``, ``"frequencies"``, ``"mesh cells"``); the
    message names the override, ``NARROWGAP_MAX_SIZE``.
    """
    limit = max_size()
    if count > limit:
        raise SizeLimitError(
            f"{name} gives {count:,} {what}, more than the limit of {limit:,} (memory and "
            f"time grow with it: nothing was computed); give fewer, or set the environment "
            f"variable NARROWGAP_MAX_SIZE={count} to run it anyway")
    return count
