"""Running a study: the points as tasks on an executor, finished points stored as they come.

Where the points run (:func:`run_study`):

* serially in this process (the default);
* ``workers=N``: a local :class:`~concurrent.futures.ProcessPoolExecutor` of N processes
  started with the ``spawn`` method (fresh interpreters, as on Windows and macOS; the build
  function and the task travel by pickle, so they must be module-level or picklable objects);
* ``scheduler="tcp://host:8786"``: a Dask cluster (``pip install "skfem-narrowgap[dask]"``),
  through ``distributed.Client(address).get_executor()``;
* ``executor=``: any :class:`concurrent.futures.Executor` you made (a Dask
  ``client.get_executor()``, an MPI pool, ...); it is not shut down afterwards. Several
  studies share one local pool through :func:`process_pool`: ``with process_pool(2) as
  pool:`` then ``run_study(study, executor=pool)`` for each, one start-up for all.

A point is one task: its model is built once and all its modes or frequencies are computed on
it. A failing point is a result, not an exception: :func:`~skfem_narrowgap.study.tasks.run_point`
catches the error in the worker and returns its type, message and traceback; a task that never
returns (a worker process that died: ``BrokenProcessPool`` for a local pool, ``KilledWorker``
from Dask) is reported the same way, with the executor's exception. The other points go on,
and a re-run of the same study into the same directory computes only what is missing.
"""

from __future__ import annotations

import ast
import contextlib
import multiprocessing
import os
import pickle
import sys
import threading
import time
import traceback
import warnings
import weakref
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass, field
from os import PathLike

from .._checks import check_size
from ..solvers.progress import Progress, ProgressLike
from .points import check_point, describe, point_key
from .result import StudyError, StudyResult, StudyWarning
from .store import ResultStore
from .tasks import run_point

__all__ = ["Study", "SchedulerError", "run_study", "process_pool", "main_guard_hint",
           "RESERVED_NAMES"]

#: Column names of the table that parameters may not take.
RESERVED_NAMES = ("point", "key", "status", "error", "wall_time_s")


class SchedulerError(ConnectionError):
    """The Dask scheduler given by its address cannot be reached; nothing was computed."""


@dataclass
class Study:
    """A parameter study: a model built per point, and what to compute on it.

    Parameters
    ----------
    build : callable
        ``build(params) -> model``: the model of one point (a
        :class:`~skfem_narrowgap.coupled.panel.CoupledPanel`, a
        :class:`~skfem_narrowgap.reference.rigid.RigidPanel`, or whatever the task takes),
        from a dict of parameters in SI units. For process pools and Dask it must pickle: a
        module-level function, or an object with a ``request()`` method describing it.
    points : sequence of dict
        The parameter points (:func:`~skfem_narrowgap.study.points.grid`,
        :func:`~skfem_narrowgap.study.points.zipped` or a list of dicts); names carry the
        unit (``h0_m``, ``pressure_pa``) and become table columns.
    task : Modes, Harmonic, RigidResponse or another task
        What to compute at each point (:mod:`skfem_narrowgap.study.tasks`).
    name : str
        A title for the report.
    tag : str
        Free text that enters the point keys: change it to compute everything again after
        changing the build function's code (the keys know its name, not its code).

    Examples
    --------
    In a module (the build function must pickle for ``workers=`` and Dask)::

        from skfem_narrowgap.paper.flexible_panel import panel_system
        from skfem_narrowgap.study import Modes, Study, grid

        def build(p):
            return panel_system(p["h0_m"], 8, model=p["model"])

        if __name__ == "__main__":
            study = Study(build, grid(h0_m=[3e-3, 1e-2], model=["viscothermal", "inviscid"]),
                          Modes(n_modes=2))
            result = study.run("out", workers=2)
            result.table.to_csv("modes.csv")
    """

    build: Callable[[dict], object]
    points: Sequence[Mapping]
    task: Callable
    name: str = "study"
    tag: str = ""
    _keys: list[str] = field(init=False, repr=False, default_factory=list)

    def __post_init__(self) -> None:
        if not callable(self.build):
            raise TypeError(f"build must be a callable build(params) -> model, got "
                            f"{self.build!r}")
        if not (callable(self.task) and callable(getattr(self.task, "request", None))):
            raise TypeError(f"task must be a task object (Modes, Harmonic, RigidResponse, or "
                            f"one with request() and __call__(model)), got {self.task!r}")
        if isinstance(self.points, Mapping):
            raise TypeError("points must be a sequence of dicts (one per point); for one "
                            "point write [point]")
        if isinstance(self.points, Sequence):  # before a billion keys are hashed
            check_size("Study points", len(self.points), "points")
        self.points = [check_point(p, f" (point {i})") for i, p in enumerate(self.points)]
        if not self.points:
            raise ValueError("a study needs at least one point")
        for i, p in enumerate(self.points):
            bad = sorted(set(p) & set(RESERVED_NAMES))
            if bad:
                raise ValueError(f"parameter name {bad[0]!r} (point {i}) is reserved for a "
                                 f"table column; reserved: {', '.join(RESERVED_NAMES)}")
        request = self.request()
        self._keys = [point_key(p, request) for p in self.points]
        seen: dict[str, int] = {}
        for i, k in enumerate(self._keys):
            if k in seen:
                raise ValueError(f"points {seen[k]} and {i} are the same point "
                                 f"{self.points[i]!r}: each point must differ")
            seen[k] = i

    def request(self) -> dict:
        """What every point is asked: the build function (by name, or its ``request()``),
        the task and the tag, as a JSON-ready dict; part of every point key."""
        return {"build": describe(self.build), "task": describe(self.task),
                "tag": str(self.tag)}

    @property
    def keys(self) -> list[str]:
        """The stable key of each point (:func:`~skfem_narrowgap.study.points.point_key`)."""
        return list(self._keys)

    @property
    def parameter_names(self) -> list[str]:
        """The parameter names over all points, in first-seen order."""
        names: list[str] = []
        for p in self.points:
            names += [n for n in p if n not in names]
        return names

    def run(self, out: str | PathLike | None = None, *,
            executor: Executor | None = None, workers: int | None = None,
            scheduler: str | None = None, progress: ProgressLike = None,
            on_point: Callable[[int, dict], object] | None = None) -> StudyResult:
        """``run_study(self, out, ...)``: see :func:`run_study`."""
        return _run(self, out, executor, workers, scheduler, progress, on_point)


class _SpawnPool(ProcessPoolExecutor):
    """A pool of spawned processes whose futures cancelled by ``shutdown(wait=True,
    cancel_futures=True)`` are reported to whoever waits for them (``as_completed`` in
    another thread's :func:`run_study`): ``Future.cancel`` alone does not wake the waiters,
    which would then wait for ever."""

    def __init__(self, workers: int) -> None:
        super().__init__(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
        self._futures: weakref.WeakSet = weakref.WeakSet()
        self._futures_lock = threading.Lock()  # a submission is recorded before the wake-up

    def submit(self, fn, /, *args, **kwargs):
        with self._futures_lock:
            future = super().submit(fn, *args, **kwargs)
            self._futures.add(future)
        return future

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        super().shutdown(wait=wait, cancel_futures=cancel_futures)
        with self._futures_lock:
            for future in list(self._futures):
                if future.cancelled():
                    # the executor's part: a future cancelled and not yet notified wakes
                    # its waiters (RuntimeError: it was, when it left the queue)
                    with contextlib.suppress(RuntimeError):
                        future.set_running_or_notify_cancel()


#: Local worker processes per core at most (a study's points are CPU-bound: more processes
#: than cores only share them, and each holds its own model in memory).
WORKERS_PER_CORE = 4


def _spawn_pool(workers) -> ProcessPoolExecutor:
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be an integer >= 1 (local processes), got {workers!r}")
    cores = os.cpu_count() or 1
    if workers > WORKERS_PER_CORE * cores:
        raise ValueError(f"workers = {workers} is more than {WORKERS_PER_CORE} local processes "
                         f"per core ({cores} cores: valid range [1, "
                         f"{WORKERS_PER_CORE * cores}]); for more, run on a Dask cluster "
                         f"(scheduler=)")
    return _SpawnPool(workers)


@contextmanager
def process_pool(workers: int) -> Iterator[ProcessPoolExecutor]:
    """A local pool of ``workers`` spawned processes, the one ``run_study(..., workers=N)``
    makes, to share between several studies: ``run_study(study, executor=pool)`` for each
    (or ``pool.submit(fn, ...)`` for other work), the processes started once.

    On leaving the ``with`` block, normally or by an exception (Ctrl-C included), the pool is
    shut down: the tasks not started are cancelled (a study running on it, e.g. from another
    thread, then reports them as failed points, ``CancelledError``, and returns), the running
    ones are waited for.

    Parameters
    ----------
    workers : int
        Processes (>= 1), started with the ``spawn`` method (module docstring).

    Examples
    --------
    In a module (the build functions and tasks must pickle)::

        with process_pool(2) as pool:
            modes = run_study(Study(build, points, Modes(2)), executor=pool)
            rigid = run_study(Study(build_rigid, points, RigidResponse()), executor=pool)
    """
    pool = _spawn_pool(workers)
    try:
        yield pool
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


@contextmanager
def _executor(executor, workers, scheduler) -> Iterator[Executor | None]:
    """The executor to run on (None: serially in this process); ours are shut down after."""
    given = [n for n, v in (("executor", executor), ("workers", workers),
                            ("scheduler", scheduler)) if v is not None]
    if len(given) > 1:
        raise ValueError(f"give at most one of executor, workers and scheduler, got "
                         f"{' and '.join(given)}")
    if executor is not None:
        if not isinstance(executor, Executor):
            raise TypeError(f"executor must be a concurrent.futures.Executor (e.g. "
                            f"distributed.Client(...).get_executor()), got {executor!r}")
        yield executor
    elif workers is not None:
        with process_pool(workers) as pool:
            yield pool
    elif scheduler is not None:
        if not isinstance(scheduler, str) or not scheduler.strip():
            raise ValueError(f"scheduler must be the address of a Dask scheduler (e.g. "
                             f"'tcp://10.0.0.1:8786'), got {scheduler!r}")
        try:
            import distributed
        except ImportError:
            raise ImportError('scheduler= needs Dask: pip install "skfem-narrowgap[dask]"'
                              ) from None
        try:
            client = distributed.Client(scheduler)
        except (OSError, TimeoutError) as exc:  # refused, unknown host, timed out
            raise SchedulerError(f"cannot reach the Dask scheduler at {scheduler!r} "
                                 f"({type(exc).__name__}: {exc}); is it running, and is the "
                                 f"address tcp://HOST:PORT right? Nothing was computed"
                                 ) from None
        try:
            yield client.get_executor()
        finally:
            client.close()
    else:
        yield None


def _check_picklable(study: Study) -> None:
    for what, obj in (("build", study.build), ("task", study.task)):
        try:
            pickle.dumps(obj)
        except Exception as exc:
            raise TypeError(f"{what} must pickle to run on worker processes ({exc}); use a "
                            f"module-level function or a picklable object (not a lambda or a "
                            f"nested function), or run serially") from None


def _has_main_guard(source: str) -> bool:
    """True if ``source`` compares ``__name__`` with something (``if __name__ ==
    "__main__":``), or cannot be parsed (then nothing is claimed)."""
    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError):
        return True
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare):
            names = [node.left, *node.comparators]
            if any(isinstance(n, ast.Name) and n.id == "__name__" for n in names):
                return True
    return False


def main_guard_hint() -> str:
    """What to do when the running script has no ``if __name__ == "__main__":`` guard (empty
    when it has one, or runs interactively): spawned workers import the script again, and
    a study at its top level then starts processes inside each of them, which ends them."""
    path = getattr(sys.modules.get("__main__"), "__file__", None)
    if not path:
        return ""
    try:
        with open(path, encoding="utf-8") as fh:
            source = fh.read()
    except (OSError, UnicodeDecodeError):
        return ""
    if _has_main_guard(source):
        return ""
    return (f'the script {path} has no `if __name__ == "__main__":` guard: each worker '
            f"process (started by 'spawn') imports the script again, runs the study at its "
            f"top level and dies starting processes of its own; put the code that runs the "
            f'study under `if __name__ == "__main__":` (see docs/study.rst, "Where the points '
            f'run"), or run serially (no workers=)')


def _lost(key: str, params: dict, exc: BaseException, guard_hint: str = "") -> dict:
    """The outcome of a task that never returned: the executor's exception."""
    name = type(exc).__name__
    hint = {"BrokenProcessPool": (f" ({guard_hint})" if guard_hint else
                                  " (a worker process died; every point still running in "
                                  "the pool is lost with it)"),
            "KilledWorker": " (Dask: the workers running this point died, more often than "
                            "distributed.scheduler.allowed-failures allows)"}.get(name, "")
    return {"key": key, "params": dict(params), "status": "failed", "error_type": name,
            "error": f"{exc}{hint}", "seconds": float("nan"), "warnings": [],
            "traceback": "".join(traceback.format_exception(type(exc), exc,
                                                            exc.__traceback__))}


def _records_done_before(study: Study, keys: list[str], store: ResultStore | None,
                         request: dict) -> list[dict | None]:
    """The record of each point found done in ``store`` (None: to compute); writes the study."""
    records: list[dict | None] = [None] * len(keys)
    if store is not None:
        store.write_study({"name": study.name, "request": request,
                           "points": [{"point": i, "key": k, "params": p} for i, (k, p)
                                      in enumerate(zip(keys, study.points, strict=True))]})
        for i, k in enumerate(keys):
            records[i] = store.load(k)
    return records


def _start_report(study: Study, progress: ProgressLike, total: int, skipped: int,
                  n_todo: int) -> Progress:
    """The progress report of the run, noting the points done in an earlier run."""
    label = "study" if study.name == "study" else f"study {study.name!r}"
    report = Progress(progress, label, total=total, unit="s left")
    if skipped:
        report.note(f"{skipped} of {total} points done in an earlier run, "
                    f"{n_todo} to compute")
    return report


@dataclass
class _Finish:
    """What happens to each finished point: stored, recorded, reported (called once per point)."""

    store: ResultStore | None
    request: dict
    records: list[dict | None]
    report: Progress
    total: int
    skipped: int
    n_todo: int
    on_point: Callable[[int, dict], object] | None = None
    arrays: dict[str, dict] = field(init=False, default_factory=dict)
    count: int = field(init=False, default=0)
    t_run: float = field(init=False, default_factory=time.perf_counter)

    def __call__(self, i: int, outcome: dict) -> None:
        self.count += 1
        if self.store is not None:
            if outcome["status"] == "done":
                self.store.write_done(outcome, self.request)
            else:
                self.store.write_failed(outcome, self.request)
        if outcome["status"] == "done" and self.store is None:
            self.arrays[outcome["key"]] = outcome.get("arrays") or {}
        self.records[i] = {k: v for k, v in outcome.items() if k != "arrays"}
        if self.on_point is not None:
            self.on_point(i, self.records[i])
        if outcome["status"] != "done":
            self.report.note(f"point {i} {outcome['params']} failed: "
                             f"{outcome['error_type']}: {outcome['error']}")
        left = (time.perf_counter() - self.t_run) / self.count * (self.n_todo - self.count)
        self.report(self.skipped + self.count, self.total, left)


def _run_on_pool(pool: Executor, study: Study, keys: list[str], todo: list[int],
                 finish: _Finish) -> None:
    """Submit the points ``todo`` to ``pool`` and finish each as it completes; on an
    interruption or error, cancel the ones not started."""
    dask = type(pool).__module__.split(".")[0] == "distributed"
    if dask or isinstance(pool, ProcessPoolExecutor):
        _check_picklable(study)
    # Dask: a new task per submission (pure=False), so that a re-run on the same
    # client does not get the erred result of an earlier attempt back
    extra = {"pure": False} if dask else {}
    futures = {pool.submit(run_point, study.build, study.task, study.points[i],
                           keys[i], **extra): i for i in todo}
    guard = main_guard_hint() if isinstance(pool, ProcessPoolExecutor) else ""
    try:
        for fut in as_completed(futures):
            i = futures[fut]
            try:
                outcome = fut.result()
            except Exception as exc:  # the task never returned: a lost worker
                outcome = _lost(keys[i], study.points[i], exc, guard)
            finish(i, outcome)
    except BaseException:
        for fut in futures:
            fut.cancel()
        raise


def run_study(study: Study, out: str | PathLike | None = None, *,
              executor: Executor | None = None, workers: int | None = None,
              scheduler: str | None = None, progress: ProgressLike = None,
              on_point: Callable[[int, dict], object] | None = None) -> StudyResult:
    """Compute every point of ``study`` that is not done yet (module docstring).

    SI units and ``exp(i omega t)`` in every result (the task's columns say the unit).

    Parameters
    ----------
    study : Study
        The points, the build function and the task.
    out : str or path-like, optional
        Results directory (:class:`~skfem_narrowgap.study.store.ResultStore`): every point is
        written there as it finishes, and points found done there are not computed again.
        Without it nothing is written and nothing is skipped.
    executor : concurrent.futures.Executor, optional
        Run the points on it (not shut down afterwards).
    workers : int, optional
        Run on a new local pool of this many spawned processes (>= 1).
    scheduler : str, optional
        Address of a Dask scheduler (``"tcp://host:8786"``; needs the ``dask`` extra).
    progress : None, True or callable
        True: points done / total and the estimated seconds left on stderr (a tqdm bar on a
        terminal); a callable ``progress(done, total, seconds_left)`` after each point
        (:mod:`skfem_narrowgap.solvers.progress`).
    on_point : callable, optional
        ``on_point(i, record)``, called in this process as each point computed in this run
        finishes (done or failed, in the order they finish), after it is stored: ``i`` its
        position in the study, ``record`` its record (as in :attr:`StudyResult.records`:
        ``status``, ``params``, ``columns``, ``seconds``, ...). Points found done in ``out``
        are not reported. An exception it raises ends the run (points not started are
        cancelled).

    Returns
    -------
    StudyResult
        The records of all points in the study's order, the table and the failures. Failed
        points do not raise: call :meth:`StudyResult.check` for that. When every point
        failed, a :class:`~skfem_narrowgap.study.result.StudyWarning` says so, with the
        first error.

    Raises
    ------
    ValueError
        More than one of ``executor``, ``workers``, ``scheduler``; ``workers`` < 1.
    SchedulerError
        The scheduler at ``scheduler`` cannot be reached (a ``ConnectionError``).
    TypeError
        ``build`` or ``task`` does not pickle and the points run on worker processes.
    StudyError
        Every worker process died because the script that runs the study has no
        ``if __name__ == "__main__":`` guard (the message says so and what to do).
    """
    return _run(study, out, executor, workers, scheduler, progress, on_point)


def _all_failed(result: StudyResult) -> None:
    """Say loudly that every point failed: raise for a script without the ``__main__``
    guard on worker processes (nothing can work), else warn with the first error."""
    first = result.failures[0]
    n = len(result.records)
    if first["error_type"] == "BrokenProcessPool" and "__main__" in first["error"]:
        raise StudyError(f"all {n} points of the study failed: {first['error']}")
    where = "" if result.directory is None else f"; tracebacks in {result.directory / 'failed'}"
    warnings.warn(f"every point of the study failed ({n} of {n}); the first, point "
                  f"{first['point']} {first['params']}: {first['error_type']}: "
                  f"{first['error']}{where}; StudyResult.check() raises with all of them",
                  StudyWarning, stacklevel=4)


def _run(study, out, executor, workers, scheduler, progress, on_point) -> StudyResult:
    """:func:`run_study` (two frames below the user's call, for the warning)."""
    if not isinstance(study, Study):
        raise TypeError(f"study must be a Study, got {type(study).__name__}")
    t0 = time.perf_counter()
    request = study.request()
    store = None if out is None else ResultStore(out)
    keys = study.keys
    records = _records_done_before(study, keys, store, request)
    todo = [i for i, r in enumerate(records) if r is None]
    skipped = len(keys) - len(todo)
    report = _start_report(study, progress, len(keys), skipped, len(todo))
    finish = _Finish(store, request, records, report, len(keys), skipped, len(todo),
                     on_point)
    with _executor(executor, workers, scheduler) as pool:
        if pool is None:
            for i in todo:
                finish(i, run_point(study.build, study.task, study.points[i], keys[i]))
        elif todo:
            _run_on_pool(pool, study, keys, todo, finish)
    report.close()
    result = StudyResult(study, None if store is None else store.directory, records,
                         finish.count, skipped, time.perf_counter() - t0, finish.arrays)
    if records and all(r["status"] != "done" for r in records):
        _all_failed(result)
    return result
