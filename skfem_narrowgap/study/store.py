"""The results directory of a study: one file per finished point, written as it completes.

Layout of the directory ``out``::

    out/study.json             the study: its request and its points with their keys
    out/points/<key>.json      a finished point: parameters, table columns, timing, warnings
    out/points/<key>.npz       its raw arrays (numpy, complex kept), written before the .json
    out/failed/<key>.json      a failed point: parameters, error, traceback text

Every file is written to a temporary file in the same folder and moved into place with
:func:`os.replace`, so a file is either complete or absent, whatever interrupts the run. A
point counts as done when its ``points/<key>.json`` exists and reads; nothing in
``points/`` is ever rewritten or removed, so a re-run only adds points. A failed point's
file is replaced by a later attempt and removed once the point completes.
"""

from __future__ import annotations

import json
import os
import tempfile
from os import PathLike
from pathlib import Path

import numpy as np

from ..tables import jsonable

__all__ = ["ResultStore"]


def _atomic_write(path: Path, write) -> None:
    """Call ``write(binary file)`` on a temporary file beside ``path``, then move it there."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _write_json(path: Path, data) -> None:
    text = json.dumps(jsonable(data), indent=1, allow_nan=False) + "\n"
    _atomic_write(path, lambda fh: fh.write(text.encode("utf-8")))


class ResultStore:
    """The append-only results directory of a study (module docstring).

    Parameters
    ----------
    directory : str or path-like
        The output directory; created with its ``points/`` and ``failed/`` folders.
    """

    def __init__(self, directory: str | PathLike) -> None:
        self.directory = Path(directory)
        if self.directory.exists() and not self.directory.is_dir():
            raise ValueError(f"out must be a directory, got the file {self.directory}")
        self.points_dir = self.directory / "points"
        self.failed_dir = self.directory / "failed"
        for d in (self.directory, self.points_dir, self.failed_dir):
            d.mkdir(parents=True, exist_ok=True)

    def __repr__(self) -> str:
        return f"ResultStore({str(self.directory)!r})"

    # ---------------------------------------------------------------- reading
    def load(self, key: str) -> dict | None:
        """The record of the finished point ``key``, or None if it is not done (or its file
        does not read as a record: then it is computed again)."""
        path = self.points_dir / f"{key}.json"
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        if not isinstance(record, dict) or record.get("key") != key \
                or record.get("status") != "done":
            return None
        return record

    def load_failure(self, key: str) -> dict | None:
        """The record of the last failed attempt at ``key``, or None."""
        try:
            return json.loads((self.failed_dir / f"{key}.json").read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None

    def arrays(self, key: str) -> dict[str, np.ndarray]:
        """The raw arrays of the finished point ``key`` (empty if it saved none)."""
        path = self.points_dir / f"{key}.npz"
        if not path.exists():
            return {}
        with np.load(path, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}

    # ---------------------------------------------------------------- writing
    def write_study(self, description: dict) -> Path:
        """Write ``study.json`` (the study's request and points)."""
        path = self.directory / "study.json"
        _write_json(path, description)
        return path

    def write_done(self, outcome: dict, request) -> Path:
        """Store a finished point: its arrays (``.npz``), then its record (``.json``); the
        record of an earlier failure of the point is removed."""
        key = outcome["key"]
        arrays = outcome.get("arrays") or {}
        if arrays:
            _atomic_write(self.points_dir / f"{key}.npz",
                          lambda fh: np.savez(fh, **{k: np.asarray(v)
                                                     for k, v in arrays.items()}))
        record = {k: v for k, v in outcome.items() if k != "arrays"}
        record["request"] = request
        record["arrays"] = sorted(arrays)
        path = self.points_dir / f"{key}.json"
        _write_json(path, record)
        (self.failed_dir / f"{key}.json").unlink(missing_ok=True)
        return path

    def write_failed(self, outcome: dict, request) -> Path:
        """Store (replace) the record of a failed attempt at a point."""
        record = {k: v for k, v in outcome.items() if k not in ("arrays", "columns")}
        record["request"] = request
        path = self.failed_dir / f"{outcome['key']}.json"
        _write_json(path, record)
        return path
