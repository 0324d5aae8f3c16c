"""The outcome of a study (:func:`~skfem_narrowgap.study.run.run_study`): its records, the
tidy table, the failures and each point's raw arrays (SI units, ``exp(i omega t)``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np

from .store import ResultStore
from .table import StudyTable

__all__ = ["StudyResult", "StudyError", "StudyWarning"]


class DescribedStudy(Protocol):
    """What a result needs of its :class:`~skfem_narrowgap.study.run.Study`: its name and
    the names of its parameters (the table's columns)."""

    name: str
    parameter_names: list[str]


class StudyError(RuntimeError):
    """Points of a study failed (:meth:`StudyResult.check`); the message lists them."""


class StudyWarning(UserWarning):
    """Every point of a study failed (:func:`~skfem_narrowgap.study.run.run_study`): the
    message gives the first error; :meth:`StudyResult.check` raises with all of them."""


@dataclass
class StudyResult:
    """The outcome of :func:`run_study`.

    Attributes
    ----------
    study : Study
        The study that was run (:class:`~skfem_narrowgap.study.run.Study`).
    directory : pathlib.Path or None
        The results directory (None for a run without ``out``).
    records : list of dict
        Per point, in the study's order: the stored record (``status`` ``"done"`` or
        ``"failed"``, ``params``, ``key``, ``columns``, ``seconds``, ``warnings``, ...).
    computed : int
        Points computed in this run (done or failed).
    skipped : int
        Points found done in ``directory`` and not computed again.
    seconds : float
        Wall time of the run, s.
    """

    study: DescribedStudy
    directory: Path | None
    records: list[dict]
    computed: int
    skipped: int
    seconds: float
    _arrays: dict[str, dict] = field(default_factory=dict, repr=False)

    @property
    def table(self) -> StudyTable:
        """The tidy table: one row per point and mode (or frequency), failed points one row
        each with ``status = "failed"`` (:class:`~skfem_narrowgap.study.table.StudyTable`)."""
        return StudyTable.from_records(self.records, self.study.parameter_names)

    @property
    def failures(self) -> list[dict]:
        """The failed points: ``point`` (position), ``key``, ``params``, ``error_type``,
        ``error``, ``traceback`` (text)."""
        return [{"point": i, "key": r["key"], "params": r["params"],
                 "error_type": r.get("error_type", ""), "error": r.get("error", ""),
                 "traceback": r.get("traceback", "")}
                for i, r in enumerate(self.records) if r["status"] != "done"]

    @property
    def ok(self) -> bool:
        """Every point done."""
        return not self.failures

    def check(self) -> StudyResult:
        """Raise :class:`StudyError` naming the failed points, if any; else return self."""
        bad = self.failures
        if bad:
            lines = [f"point {f['point']} {f['params']}: {f['error_type']}: {f['error']}"
                     for f in bad]
            where = f" (tracebacks in {self.directory / 'failed'})" if self.directory else ""
            raise StudyError(f"{len(bad)} of {len(self.records)} points failed{where}:\n"
                             + "\n".join(lines))
        return self

    def arrays(self, point: int) -> dict[str, np.ndarray]:
        """The raw arrays of point ``point`` (position in the study), as the task names them
        (:mod:`~skfem_narrowgap.study.tasks`): SI units, complex kept, ``exp(i omega t)``;
        raises ``ValueError`` for a failed point (naming its parameters and error)."""
        if not 0 <= point < len(self.records):
            raise ValueError(f"point must be in [0, {len(self.records) - 1}], got {point}")
        r = self.records[point]
        if r["status"] != "done":
            raise ValueError(f"point {point} {r['params']} failed: {r.get('error_type')}: "
                             f"{r.get('error')}")
        if r["key"] in self._arrays:
            return dict(self._arrays[r["key"]])
        if self.directory is None:
            return {}
        return ResultStore(self.directory).arrays(r["key"])

    def __repr__(self) -> str:
        n = len(self.records)
        done = sum(r["status"] == "done" for r in self.records)
        where = "in memory" if self.directory is None else str(self.directory)
        return (f"StudyResult({self.study.name!r}: {done}/{n} points done, "
                f"{n - done} failed, {self.skipped} from an earlier run, "
                f"{self.seconds:.3g} s; {where})")
