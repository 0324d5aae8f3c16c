"""Parameter studies: a grid of points, a model built per point, results in one tidy table.

* :mod:`~skfem_narrowgap.study.points`: grids and lists of points, their stable keys;
* :mod:`~skfem_narrowgap.study.tasks`: what to compute at a point (modes, a harmonic
  response, a rigid panel's characteristics) and the function a worker runs;
* :mod:`~skfem_narrowgap.study.store`: the append-only results directory;
* :mod:`~skfem_narrowgap.study.run`: :class:`Study` and :func:`run_study` (serial, a spawned
  process pool, Dask or any executor; progress; failures);
* :mod:`~skfem_narrowgap.study.table`: the tidy table (CSV, JSON);
* :mod:`~skfem_narrowgap.study.files.builder`: the panel a study file describes;
* :mod:`~skfem_narrowgap.study.files.keys`: the keys of a study file and the checks of
  their values;
* :mod:`~skfem_narrowgap.study.files.compute`: its ``[compute]`` table as a task;
* :mod:`~skfem_narrowgap.study.files.read`: study files (TOML), read into a study;
* :mod:`~skfem_narrowgap.study.report`: the report and plots of ``narrowgap study``.

SI units throughout, time dependence ``exp(i omega t)``.
"""

from __future__ import annotations

from .points import grid, point_key, point_list, zipped
from .result import StudyError, StudyResult, StudyWarning
from .run import SchedulerError, Study, run_study
from .store import ResultStore
from .table import StudyTable
from .tasks import Harmonic, Modes, PointResult, RigidResponse, run_point

__all__ = ["grid", "zipped", "point_list", "point_key", "Study", "StudyResult", "StudyError",
           "StudyWarning",
           "SchedulerError", "run_study", "ResultStore", "StudyTable", "Modes", "Harmonic",
           "RigidResponse", "PointResult", "run_point"]
