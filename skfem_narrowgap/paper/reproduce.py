"""``narrowgap reproduce``: every table and figure of the paper the code can compute, with the
paper's numbers beside ours, written to a directory as JSON, CSV, PNG and a Markdown report.

Outputs are never lost or mixed (:func:`run`): everything is written to a temporary directory
beside the target and moved into place only when the whole run has succeeded, with a manifest
(:data:`~skfem_narrowgap.paper.output_directory.MANIFEST`) listing the files written, by
which a later run recognises them as a previous reproduction's and replaces them as a whole.
A directory holding files that no reproduction wrote is refused unless ``overwrite=True``.

This module runs the parts in turn, each in a module of its own: the stages of the
computation (:mod:`skfem_narrowgap.paper.stages`, its sweeps parameter studies of
:mod:`skfem_narrowgap.study`), the Markdown report (:mod:`skfem_narrowgap.paper.report`), the
figures (:mod:`skfem_narrowgap.paper.figures`) and the output directory's safe install
(:mod:`skfem_narrowgap.paper.output_directory`).
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import sys
import time
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .._checks import ModelValidityWarning
from .figures import write_figures
from .output_directory import (
    DATA_FILES,
    MANIFEST,
    install,
    make_tmp,
    manifest_text,
    previous_outputs,
    target_path,
)
from .report import report_markdown
from .stages import STAGES, Stages, check_n_sweep, compute

# compute, OutputDirectoryError, MANIFEST and STAGES: in the __all__ of the modules defining them
__all__ = ["run"]


def _write_csv(path: Path, rows: list[dict]) -> None:
    keys = [k for k in rows[0] if not isinstance(rows[0][k], list | dict)]
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r[k] is None else r[k]) for k in keys})


def _json_default(obj):
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, complex):
        return {"re": obj.real, "im": obj.imag}
    raise TypeError(f"cannot serialise {type(obj)}")


def _write_json(path: Path, results: dict) -> None:
    with path.open("w") as f:
        json.dump(results, f, indent=1, default=_json_default, allow_nan=False)


def run(out: str | os.PathLike = "reproduction",
        progress: bool | Callable[[str], None] | None = True, n_sweep: int = 30, *,
        overwrite: bool = False, workers: int | None = None) -> dict:
    """Run every benchmark and write ``results.json``, CSV files, PNG figures, ``report.md``.

    Nothing is lost or mixed: the outputs are written to a temporary directory beside ``out``
    (same filesystem) and moved into place only after the whole run has succeeded, with
    :data:`~skfem_narrowgap.paper.output_directory.MANIFEST` listing them. A failure (an
    error, a full disk, Ctrl-C) removes the temporary directory and leaves ``out`` as it
    was. A previous reproduction's outputs in ``out`` (listed by its manifest) are replaced
    as a whole: files it wrote that this run does not write again are removed.

    Parameters
    ----------
    out : str or path-like
        Output directory: new (created, with its parents), empty, or holding a previous
        reproduction. Not the empty string (use ``"."`` for the current directory).
    progress : bool, None or callable(str)
        True: one report per stage (:data:`~skfem_narrowgap.paper.stages.STAGES`) and
        messages inside the stages, as a tqdm bar on a terminal and plain lines on stderr
        otherwise
        (:class:`~skfem_narrowgap.solvers.progress.Progress`); False or None: silent; a
        callable: called with each message.
    n_sweep : int
        Number of gap widths in the model curves of figures 5, 6, 8, 9 (>= 2).
    overwrite : bool
        Write into ``out`` although it holds files that no reproduction wrote: those are
        kept, files of the output names replaced.
    workers : int, optional
        Processes: 1, or 2 (the sweeps, stages 4-6, on a worker process of the study
        layer while this one computes the tables; the same numbers); default 2 on a machine
        with two cores or more (:func:`~skfem_narrowgap.paper.stages.compute`).

    Returns
    -------
    dict
        The content of ``results.json``.

    Raises
    ------
    ~skfem_narrowgap.paper.output_directory.OutputDirectoryError
        ``out`` holds files that no reproduction wrote and ``overwrite`` is False (raised
        before any computation).
    ValueError
        ``out`` is the empty string or a file, or ``n_sweep`` < 2.
    OSError
        The temporary directory beside ``out`` cannot be made or the files not moved.
    """
    check_n_sweep(n_sweep)
    target = target_path(out)
    previous_outputs(target, overwrite)  # refuse before the work, not after
    stages = Stages(progress, len(STAGES))
    stages.render_figures = True  # with two workers, figures drawn as their data are ready
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = make_tmp(target)
    try:
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            # the report lists the gaps outside the model's validity, each once (the rows'
            # validity_warnings): the paper's own 50-60 mm gaps exceed the narrowness 0.1
            warnings.simplefilter("ignore", ModelValidityWarning)
            results = compute(n_sweep, stages, workers)
        stages.start(len(STAGES) - 1)
        figures = write_figures(tmp, results, stages.say, stages.rendered_figures)
        results["meta"]["run_time_s"] = time.perf_counter() - t0
        results["meta"]["figures"] = [name for name, _ in figures]
        _write_csv(tmp / "table3.csv", results["table3"])
        _write_csv(tmp / "flexible_panel.csv", results["flexible_panel"])
        _write_csv(tmp / "table1.csv", results["table1"])
        _write_csv(tmp / "table2.csv", results["table2"])
        for kind in ("translating", "rotating"):
            _write_csv(tmp / f"validation_{kind}.csv", results["validation"][kind]["rows"])
        _write_json(tmp / "results.json", results)
        (tmp / "report.md").write_text(report_markdown(results, figures))
        names = list(DATA_FILES) + results["meta"]["figures"]
        (tmp / MANIFEST).write_text(manifest_text(names + [MANIFEST]))
        install(tmp, target, names, overwrite, stages.say)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        stages.close()
        raise
    stages.end(len(STAGES) - 1)
    stages.say(f"wrote {target / 'report.md'}, results.json, table1-3.csv, flexible_panel.csv, "
               "validation_translating.csv, validation_rotating.csv "
               f"and {len(figures)} figures (listed in {MANIFEST})")
    stages.close()
    return results


if __name__ == "__main__":  # pragma: no cover
    run(sys.argv[1] if len(sys.argv) > 1 else "reproduction")
