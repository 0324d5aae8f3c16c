"""The parameter points of a study: a grid or a list, and the stable key of each point.

A point is a dict of named parameters, each a number (``int`` or finite ``float``), a string
or a bool; names say the unit, as the table columns do (``h0_m``, ``pressure_pa``,
``model``). The key of a point is a hash of its parameters and of the study's request (what
is built and computed), computed from a canonical JSON text, so that it is the same on every
machine and in every run: a re-run recognises the points it has already done by their keys.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import numbers
from collections.abc import Iterable, Mapping, Sequence

from .._checks import check_size

__all__ = ["grid", "zipped", "point_list", "check_point", "describe", "canonical_json",
           "point_key"]

#: Hex digits of a point key (64 bits of SHA-256: collisions need ~4e9 points).
KEY_DIGITS = 16


def _check_value(name: str, value, where: str):
    if isinstance(value, bool | str):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        x = float(value)
        if not math.isfinite(x):
            raise ValueError(f"parameter {name!r}{where} must be finite, got {value!r}")
        return x
    raise TypeError(f"parameter {name!r}{where} must be a number, a string or a bool (a "
                    f"parameter is one table cell), got {type(value).__name__} {value!r}")


def check_point(params: Mapping, where: str = "") -> dict:
    """A point as a plain dict, after checking it: names are non-empty strings, values numbers
    (finite), strings or bools. Raises ``ValueError`` / ``TypeError`` naming the parameter."""
    if not isinstance(params, Mapping):
        raise TypeError(f"a point must be a mapping of parameter names to values{where}, got "
                        f"{type(params).__name__} {params!r}")
    out = {}
    for name, value in params.items():
        if not isinstance(name, str) or not name:
            raise ValueError(f"parameter names must be non-empty strings{where}, got {name!r}")
        out[name] = _check_value(name, value, where)
    return out


def _axis(name: str, values) -> list:
    if isinstance(values, str | bytes) or not isinstance(values, Iterable):
        values = [values]
    if isinstance(values, Sequence):  # a range of 1e12 values is refused before its list
        check_size(f"axis {name!r}", len(values), "values")
    values = list(values)
    check_size(f"axis {name!r}", len(values), "values")
    if not values:
        raise ValueError(f"axis {name!r} has no values (give at least one)")
    return values


def grid(**axes) -> list[dict]:
    """Every combination of the values of the axes (the last axis varies fastest).

    Parameters
    ----------
    **axes
        Parameter name -> a value or a sequence of values, e.g.
        ``grid(h0_m=[3e-3, 10e-3], model=["viscothermal", "inviscid"])`` (SI units, the unit
        in the name).

    Returns
    -------
    list of dict
        The points, ``prod(len(values))`` of them.

    Raises
    ------
    SizeLimitError
        More points than :func:`~skfem_narrowgap._checks.max_size` (100 000 unless
        ``NARROWGAP_MAX_SIZE`` says otherwise), raised before any point is built.

    Examples
    --------
    >>> from skfem_narrowgap.study import grid
    >>> grid(h0_m=[3e-3, 10e-3], model="inviscid")
    [{'h0_m': 0.003, 'model': 'inviscid'}, {'h0_m': 0.01, 'model': 'inviscid'}]
    """
    if not axes:
        raise ValueError("grid needs at least one axis, e.g. grid(h0_m=[3e-3, 1e-2])")
    names = list(axes)
    values = [_axis(n, axes[n]) for n in names]
    sizes = " x ".join(f"{len(v)} values of {n}" for n, v in zip(names, values, strict=True))
    check_size(f"grid ({sizes})", math.prod(len(v) for v in values), "points")
    return [check_point(dict(zip(names, combo, strict=True)))
            for combo in itertools.product(*values)]


def zipped(**axes) -> list[dict]:
    """Points that pair the i-th values of every axis (all sequences of one length), e.g. a
    pressure with its temperature along an ascent: ``zipped(pressure_pa=[...],
    temperature_k=[...])`` (SI units). A single value is used at every point."""
    if not axes:
        raise ValueError("zipped needs at least one axis")
    names = list(axes)
    values = {n: _axis(n, axes[n]) for n in names}
    lengths = {n: len(v) for n, v in values.items() if len(v) != 1}
    if len(set(lengths.values())) > 1:
        raise ValueError(f"zipped axes must have one length (or one value each), got "
                         f"lengths {lengths}")
    n = max(lengths.values(), default=1)
    return [check_point({k: v[i] if len(v) > 1 else v[0] for k, v in values.items()})
            for i in range(n)]


def point_list(points: Iterable[Mapping]) -> list[dict]:
    """Checked copies of an explicit list of points (dicts of parameter name -> value, SI
    units, the unit in the name: ``[{"h0_m": 3e-3, "pressure_pa": 1e5}, ...]``)."""
    if isinstance(points, Sequence):
        check_size("point_list", len(points), "points")
    out = [check_point(p, f" (point {i})") for i, p in enumerate(points)]
    if not out:
        raise ValueError("a study needs at least one point")
    return out


def describe(obj):
    """A JSON-ready, stable description of ``obj`` for hashing a request.

    Numbers, strings, bools and None as they are (complex as ``[re, im]``, arrays and
    sequences as lists), mappings with sorted string keys, dataclasses as their type name
    and fields, functions and classes by their qualified name (``module.qualname``), objects
    with a ``request()`` method by what it returns. Anything else raises ``TypeError``: a
    ``repr`` with a memory address would change every run.
    """
    if obj is None or isinstance(obj, bool | str):
        return obj
    if isinstance(obj, numbers.Integral):
        return int(obj)
    if isinstance(obj, numbers.Real):
        return float(obj)
    if isinstance(obj, numbers.Complex):
        return [float(obj.real), float(obj.imag)]
    if hasattr(obj, "request") and callable(obj.request) and not isinstance(obj, type):
        return {"type": _qualname(type(obj)), "request": describe(obj.request())}
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {"type": _qualname(type(obj)),
                **{f.name: describe(getattr(obj, f.name)) for f in dataclasses.fields(obj)}}
    if isinstance(obj, Mapping):
        return {str(k): describe(v) for k, v in sorted(obj.items(), key=lambda kv: str(kv[0]))}
    if hasattr(obj, "tolist") and callable(obj.tolist):  # numpy arrays and scalars
        return describe(obj.tolist())
    if isinstance(obj, Sequence):
        return [describe(v) for v in obj]
    if callable(obj) and hasattr(obj, "__qualname__"):
        return {"function": _qualname(obj)}
    raise TypeError(f"cannot describe {type(obj).__name__} {obj!r} stably for the study key; "
                    "use numbers, strings, sequences, dicts, dataclasses, module-level "
                    "functions, or give the object a request() method")


def _qualname(obj) -> str:
    return f"{getattr(obj, '__module__', '?')}.{getattr(obj, '__qualname__', repr(obj))}"


def canonical_json(value) -> str:
    """``value`` (JSON-ready, see :func:`describe`) as one canonical JSON text: sorted keys,
    no spaces, floats as Python's shortest round-trip ``repr``."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def point_key(params: Mapping, request) -> str:
    """The stable key of a point: the first 16 hex digits of the SHA-256 of the canonical
    JSON of ``{"params": params, "request": request}`` (``request`` as :func:`describe`
    gives it). Equal parameters (``3e-3`` and ``0.003``) give equal keys; ``1`` and ``1.0``
    differ (an integer is not a float in JSON)."""
    text = canonical_json({"params": check_point(params), "request": request})
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:KEY_DIGITS]
