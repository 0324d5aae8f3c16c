"""Plain-text tables, CSV files and JSON-ready dicts of result columns (numpy + stdlib only).

The result objects (:class:`~skfem_narrowgap.coupled.modes_result.CoupledModes`,
:class:`~skfem_narrowgap.coupled.harmonic_result.HarmonicResponse`,
:class:`~skfem_narrowgap.reference.rigid.RigidPanelResponse`) describe themselves with these
helpers; the module imports nothing else from the package.

Conventions
-----------
Column names
    ``<quantity>_<unit>`` in lower case with SI units: ``frequency_hz``, ``added_mass_kg``,
    ``omega_rad_s``, ``pressure_pa``; dimensionless quantities have no unit suffix
    (``damping_ratio``, ``vacuum_share``).
Complex values (time dependence ``exp(i omega t)``)
    Always two real columns, the part inserted before the unit: ``<quantity>_re_<unit>`` and
    ``<quantity>_im_<unit>`` (``omega_re_rad_s``, ``omega_im_rad_s``; ``<quantity>_re`` and
    ``<quantity>_im`` when dimensionless), see :func:`complex_columns`. The same two keys,
    with lists of the same nesting, are used in CSV files and in dicts.
Non-finite numbers
    CSV keeps them as written by Python: ``nan``, ``inf``, ``-inf`` (``numpy.loadtxt`` and
    ``float()`` read them back); a missing value (None) is written as ``nan``. In dicts
    (:func:`jsonable`) every non-finite float, and a missing value, becomes None, so that
    ``json.dumps(d, allow_nan=False)`` works.
"""

from __future__ import annotations

import csv
import math
import numbers
from collections.abc import Mapping, Sequence
from os import PathLike
from pathlib import Path

import numpy as np

__all__ = ["complex_columns", "jsonable", "format_value", "format_table", "write_csv"]


def complex_columns(quantity: str, values, unit: str = "") -> dict[str, np.ndarray]:
    """Real and imaginary parts of ``values`` as two named columns.

    Parameters
    ----------
    quantity : str
        Name of the quantity, e.g. ``"omega"`` or ``"w0_p1"``.
    values : array_like of complex or None
        The values; None gives None for both parts (a quantity that does not apply).
    unit : str
        Lower-case unit suffix, e.g. ``"rad_s"`` or ``"m"``; empty when dimensionless.

    Returns
    -------
    dict
        ``{quantity_re[_unit]: Re values, quantity_im[_unit]: Im values}`` (float arrays).

    Examples
    --------
    >>> from skfem_narrowgap.tables import complex_columns
    >>> complex_columns("omega", [1 + 2j], "rad_s")
    {'omega_re_rad_s': array([1.]), 'omega_im_rad_s': array([2.])}
    """
    suffix = f"_{unit}" if unit else ""
    if values is None:
        return {f"{quantity}_re{suffix}": None, f"{quantity}_im{suffix}": None}
    z = np.asarray(values, dtype=complex)
    return {f"{quantity}_re{suffix}": z.real.copy(), f"{quantity}_im{suffix}": z.imag.copy()}


def jsonable(value):
    """``value`` as plain Python objects for :func:`json.dumps` with ``allow_nan=False``.

    numpy arrays become (nested) lists, numpy scalars Python ``float``/``int``/``bool``,
    mappings dicts with ``str`` keys, tuples lists; every non-finite float (NaN, +-inf)
    becomes None (and None stays None). Complex numbers are refused (``TypeError``): split them
    with :func:`complex_columns` first, so that every output uses the same convention.

    Examples
    --------
    >>> import numpy as np
    >>> from skfem_narrowgap.tables import jsonable
    >>> jsonable({"f_hz": np.array([1.5, np.nan]), "n": np.int64(3)})
    {'f_hz': [1.5, None], 'n': 3}
    """
    if value is None or isinstance(value, str | bool | np.bool_):
        return value if not isinstance(value, np.bool_) else bool(value)
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, list | tuple):
        return [jsonable(v) for v in value]
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        x = float(value)
        return x if math.isfinite(x) else None
    if isinstance(value, numbers.Complex):
        raise TypeError(f"complex value {value!r}: split it into _re/_im with "
                        "complex_columns() first")
    raise TypeError(f"cannot make {type(value).__name__} JSON-ready: {value!r}")


def format_value(value, fmt: str = ".6g") -> str:
    """``value`` formatted with the format spec ``fmt``; None gives ``"-"``, NaN ``"nan"``,
    integers and strings are written as they are."""
    if value is None:
        return "-"
    if isinstance(value, str | bool | np.bool_):
        return str(value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        x = float(value)
        return format(x, fmt) if math.isfinite(x) else str(x)
    return format(value, fmt)


def format_table(header: Sequence[str], rows: Sequence[Sequence],
                 formats: Sequence[str] | str = ".6g", indent: str = "  ",
                 align: Sequence[str] | str = ">") -> str:
    """Fixed-width text table: one header line, then one line per row.

    Parameters
    ----------
    header : sequence of str
        Column titles (with units, e.g. ``"f (Hz)"``).
    rows : sequence of sequences
        The cells, one sequence per row, as many as ``header``; a row that is a single
        string (e.g. ``"..."``) is written as it is.
    formats : str or sequence of str
        Format spec per column (or one for all) for real numbers, see :func:`format_value`.
    indent : str
        Prefix of every line.
    align : str or sequence of str
        ``">"`` (right, the default) or ``"<"`` (left) per column (e.g. ``"<>>"``), or one
        for all.

    Examples
    --------
    >>> from skfem_narrowgap.tables import format_table
    >>> print(format_table(["f (Hz)", "xi (%)"], [[1.0, 12.345], [20.5, float("nan")]],
    ...                    [".4g", ".2f"]))
      f (Hz)  xi (%)
           1   12.35
        20.5     nan
    """
    ncol = len(header)
    fmts = [formats] * ncol if isinstance(formats, str) else list(formats)
    if len(fmts) != ncol:
        raise ValueError(f"need {ncol} formats, got {len(fmts)}")
    aligns = [align] * ncol if isinstance(align, str) and len(align) == 1 else list(align)
    if len(aligns) != ncol or not set(aligns) <= {"<", ">"}:
        raise ValueError(f"align must be '<' or '>' per column ({ncol}), got {align!r}")
    cells = []
    for row in rows:
        if isinstance(row, str):
            cells.append(row)
            continue
        if len(row) != ncol:
            raise ValueError(f"every row needs {ncol} cells, got {len(row)}: {row!r}")
        cells.append([format_value(v, f) for v, f in zip(row, fmts, strict=True)])
    widths = [max([len(h)] + [len(c[j]) for c in cells if not isinstance(c, str)])
              for j, h in enumerate(header)]

    def line(texts: Sequence[str]) -> str:
        return indent + "  ".join(t.rjust(n) if a == ">" else t.ljust(n)
                                  for t, n, a in zip(texts, widths, aligns, strict=True)
                                  ).rstrip()

    lines = [line(header)] + [indent + c if isinstance(c, str) else line(c) for c in cells]
    return "\n".join(lines)


def _csv_cell(value) -> str:
    if value is None:
        return "nan"
    if isinstance(value, str):
        return value
    if isinstance(value, bool | np.bool_):
        return str(int(value))
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))  # shortest string that reads back to the same double
    raise TypeError(f"CSV cells must be real numbers, strings or None (split complex values "
                    f"with complex_columns()), got {value!r}")


def write_csv(path: str | PathLike, columns: Mapping[str, Sequence | np.ndarray | None],
              n_rows: int | None = None) -> Path:
    """Write named columns to a CSV file: one header line, then one line per row.

    Parameters
    ----------
    path : str or path-like
        The file; its folder must exist. Overwritten.
    columns : mapping of str to 1-D array_like or None
        Column name (with unit, see the module docstring) -> values. A column that is None
        is written as ``nan`` in every row. Complex values are refused: split them with
        :func:`complex_columns`.
    n_rows : int, optional
        Number of rows; needed only when every column is None.

    Returns
    -------
    pathlib.Path
        The file written.

    Notes
    -----
    Floats are written with ``repr`` (the shortest decimal that reads back to the same
    double), NaN and infinities as ``nan``, ``inf``, ``-inf``; integers as integers. The file
    reads back with ``numpy.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)`` (all columns
    numeric) or with :class:`csv.DictReader`.
    """
    names = list(columns)
    if not names:
        raise ValueError("no columns to write")
    data = {}
    for name in names:
        col = columns[name]
        if col is None:
            data[name] = None
            continue
        a = np.asarray(col, dtype=object) if not isinstance(col, np.ndarray) else col
        if a.ndim != 1:
            raise ValueError(f"column {name!r} must be 1-D, got shape {a.shape}")
        if np.iscomplexobj(a):
            raise TypeError(f"column {name!r} is complex: split it with complex_columns()")
        data[name] = a
    lengths = {len(a) for a in data.values() if a is not None}
    if n_rows is not None:
        lengths.add(int(n_rows))
    if len(lengths) != 1:
        raise ValueError(f"columns of different lengths {sorted(lengths)}: "
                         f"{ {k: None if a is None else len(a) for k, a in data.items()} }")
    n = lengths.pop()
    out = Path(path)
    with out.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(names)
        for i in range(n):
            writer.writerow([_csv_cell(None if data[k] is None else data[k][i])
                             for k in names])
    return out
