"""The tidy table of a study: one row per point and mode (or frequency), CSV and JSON.

Columns, in this order: ``point`` (the point's position in the study), ``key`` (its stable
key, the name of its files in the results directory), the parameters (their names carry the
unit: ``h0_m``, ``pressure_pa``), ``status`` (``"done"`` or ``"failed"``), the task's columns
(``mode``, ``frequency_hz``, ``damping_ratio``, ...: see the task), ``wall_time_s`` (the
point's wall time, s) and ``error`` (``"ErrorType: message"`` for a failed point, else empty).
A failed point has one row whose task columns are missing (``nan`` in CSV, ``null`` in JSON),
so that no point is dropped silently; so has a done point whose task returned no rows (e.g.
no mode found). A task column whose name is also a parameter's or one of the columns above
(``point``, ``key``, ``status``, ``wall_time_s``, ``error``) is renamed ``result_<name>``.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator, Sequence
from os import PathLike
from pathlib import Path

import numpy as np

from ..tables import format_table, jsonable, write_csv

__all__ = ["StudyTable"]

_LEADING = ("point", "key")
_TRAILING = ("wall_time_s", "error")


class StudyTable:
    """A table of named columns of equal length (module docstring).

    Parameters
    ----------
    columns : dict of str to list
        Column name (with unit) -> values (numbers, strings or None).
    """

    def __init__(self, columns: dict[str, list]) -> None:
        lengths = {len(v) for v in columns.values()}
        if len(lengths) > 1:
            raise ValueError(f"columns of different lengths: "
                             f"{ {k: len(v) for k, v in columns.items()} }")
        self.columns = {k: list(v) for k, v in columns.items()}

    @classmethod
    def from_records(cls, records: Sequence[dict], parameter_names: Sequence[str]
                     ) -> StudyTable:
        """The table of the point records of a study (in their order)."""
        params = list(parameter_names)
        taken = {*params, *_LEADING, "status", *_TRAILING}

        def rename(name: str) -> str:
            return f"result_{name}" if name in taken else name

        task_names: list[str] = []
        for r in records:
            for name in map(rename, r.get("columns") or {}):
                if name not in task_names:
                    task_names.append(name)
        names = [*_LEADING, *params, "status", *task_names, *_TRAILING]
        cols: dict[str, list] = {n: [] for n in names}
        for i, r in enumerate(records):
            got = {rename(k): v for k, v in (r.get("columns") or {}).items()}
            rows = len(next(iter(got.values()))) if got and r["status"] == "done" else 0
            n = max(rows, 1)  # a failed point, or a done one without rows: one row
            error = "" if r["status"] == "done" else f"{r.get('error_type')}: {r.get('error')}"
            seconds = r.get("seconds")
            for j in range(n):
                cols["point"].append(i)
                cols["key"].append(r["key"])
                for p in params:
                    cols[p].append(r["params"].get(p))
                cols["status"].append(r["status"])
                for t in task_names:
                    cols[t].append(got[t][j] if t in got and j < rows else None)
                cols["wall_time_s"].append(seconds)
                cols["error"].append(error)
        return cls(cols)

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    @property
    def names(self) -> list[str]:
        """The column names."""
        return list(self.columns)

    def column(self, name: str) -> np.ndarray:
        """One column as an array (float, with nan for missing values, when numeric)."""
        if name not in self.columns:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}")
        values = self.columns[name]
        if all(v is None or (isinstance(v, int | float) and not isinstance(v, bool))
               for v in values):
            return np.array([np.nan if v is None else v for v in values], dtype=float)
        return np.array(values, dtype=object)

    def rows(self) -> Iterator[dict]:
        """The rows as dicts (column name -> value)."""
        names = self.names
        for i in range(len(self)):
            yield {n: self.columns[n][i] for n in names}

    def where(self, **values) -> StudyTable:
        """The rows whose columns equal ``values``, e.g. ``table.where(mode=0)``."""
        for name in values:
            if name not in self.columns:
                raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}")
        keep = [i for i in range(len(self))
                if all(self.columns[n][i] == v for n, v in values.items())]
        return StudyTable({n: [c[i] for i in keep] for n, c in self.columns.items()})

    def to_csv(self, path: str | PathLike) -> Path:
        """Write the table to a CSV file (one header line; missing values ``nan``; floats
        as their shortest round-trip decimal); returns its Path."""
        return write_csv(path, {n: np.array(c, dtype=object) for n, c in self.columns.items()},
                         n_rows=len(self))

    def to_dict(self) -> dict:
        """JSON-ready: ``{"columns": [names], "n_rows": n, "data": {name: [values]}}`` with
        missing and non-finite values as None."""
        return {"columns": self.names, "n_rows": len(self), "data": jsonable(self.columns)}

    def to_json(self, path: str | PathLike) -> Path:
        """Write :meth:`to_dict` to a JSON file; returns its Path."""
        out = Path(path)
        out.write_text(json.dumps(self.to_dict(), indent=1, allow_nan=False) + "\n",
                       encoding="utf-8")
        return out

    @classmethod
    def read_json(cls, path: str | PathLike) -> StudyTable:
        """A table written by :meth:`to_json`."""
        d = json.loads(Path(path).read_text(encoding="utf-8"))
        return cls({n: d["data"][n] for n in d["columns"]})

    def __repr__(self) -> str:
        """The first rows of the main columns (up to 8 columns, 10 rows)."""
        shown = [n for n in self.names if n not in ("key", "error", "wall_time_s")][:8]
        idx = list(range(min(len(self), 10)))
        rows = [[self.columns[n][i] for n in shown] for i in idx]
        for row in rows:
            for j, v in enumerate(row):
                if isinstance(v, float) and not math.isfinite(v):
                    row[j] = None
        more = f"\n  ... {len(self) - len(idx)} more rows" if len(self) > len(idx) else ""
        return (f"StudyTable: {len(self)} rows, {len(self.names)} columns\n"
                + format_table(shown, rows, ".6g") + more)
