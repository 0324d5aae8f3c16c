"""The stages of ``narrowgap reproduce`` (:data:`STAGES`): every benchmark of the paper, as
one dictionary of plain rows (:func:`compute`); writing nothing.

The stages fall into two parts of about equal time: the tables (Tables I and II with the
series, the finite element gap and the air outside the gap, and Table III; stages 1-3) and
the sweeps, parameter studies of :mod:`~skfem_narrowgap.study` (the flexible panel's gap
widths, ambient pressures and meshes of :mod:`~skfem_narrowgap.paper.flexible_panel`, the
model curves of :mod:`~skfem_narrowgap.paper.experiments`; stages 4-6). With ``workers=2``
the studies' points run on a worker process of the study layer
(:func:`~skfem_narrowgap.study.run.process_pool`, through
:func:`~skfem_narrowgap.study.run.run_study`) while this process computes the tables; the
results are the same numbers either way (the same functions on the same inputs).

:func:`compute` and :data:`STAGES` are importable from :mod:`skfem_narrowgap.paper.reproduce`
as well.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable
from concurrent.futures import Executor, ThreadPoolExecutor

import numpy as np

from .. import __version__
from .._checks import ModelValidityWarning
from ..physics.gas import PAPER_AIR
from ..physics.parameters import check_validity
from ..physics.profiles import velocity_profile
from ..solvers.progress import Progress
from ..study.run import process_pool
from .data import FLEXIBLE_PANEL, QUOTED, TABLE_I, TABLE_II
from .experiments import (
    fe_gap_load_factory,
    gap_sweep,
    phase_and_eigenvalue_table,
    table1,
    table2,
)
from .figures import FIGURE_FILES, SWEEP_KEYS, render_sweep_figures, render_table_figures
from .flexible_panel import (
    QUOTED_ADDED_MASS_KG,
    ascent_pressure_sweep,
    flexible_panel_sweep,
    mesh_refinement,
)
from .outer_air import end_corrected, outer_air_study, outer_faces
from .table3 import table3
from .validation import validation

__all__ = ["compute", "STAGES", "Stages", "FE_GAP", "FLEXIBLE_REFINEMENT", "FE_KEYS",
           "figure3_data", "check_n_sweep", "default_workers"]

#: The finite element gap of Tables I and II: 16 x 16 biquadratic elements, open edges.
FE_GAP = {"n_elements": 16, "element": "Q2"}
#: Meshes (elements per side, plate and gap) of the flexible-panel convergence check.
FLEXIBLE_REFINEMENT = (16, 32)
#: Results of the finite element gap added to each row with the suffix ``_fe``.
FE_KEYS = ("f_phase_hz", "f_eig_hz", "xi_eig_pct")

#: The stages of :func:`~skfem_narrowgap.paper.reproduce.run`, one progress report each.
STAGES = (
    "Tables I and II: rigid panels, series solution",
    "Tables I and II: rigid panels, finite element gap "
    f"({FE_GAP['n_elements']} x {FE_GAP['n_elements']} {FE_GAP['element']}), and with the "
    "air outside the gap (outer-face radiation, open-edge end correction); the validation: "
    "each rig's suspension from its widest gap, the other gaps predicted",
    "Table III: vacuum modes of the flexible panel (16, 32, 64 elements and Levy exact)",
    "flexible panel (section 4.4): first coupled mode against gap width, and at 3 mm "
    "against the ambient pressure (launch ascent, with and without slip), 16 x 16",
    f"flexible panel: mesh convergence at 3 and 10 mm, n = {FLEXIBLE_REFINEMENT}",
    "figure 3 and the model curves of figures 5, 6, 8, 9",
    "figures, CSV, JSON and report.md",
)
#: The stages of the sweeps (indices into :data:`STAGES`), on the worker process with
#: ``workers=2``.
SWEEP_STAGES = (3, 4, 5)
#: The results the validation's two figures are drawn from (on the worker process).
VALIDATION_FIGURE_KEYS = ("validation", "table1", "table2")


class Stages:
    """Progress of :func:`~skfem_narrowgap.paper.reproduce.run`: one report per stage, messages
    inside a stage; and the figures of the sweeps, where the run wants them drawn while the
    tables are computed.

    ``progress`` True: :class:`~skfem_narrowgap.solvers.progress.Progress` (a tqdm bar on a
    terminal, plain lines in a log); False or None: silent; a callable(str): called with
    each message.

    With :attr:`render_figures` set (``run`` sets it), :func:`compute` with two workers has
    the worker process draw the figures of the sweeps
    (:func:`~skfem_narrowgap.paper.figures.render_sweep_figures`) as soon as the sweeps are
    done and the two of the validation as soon as this process has computed it
    (:func:`~skfem_narrowgap.paper.figures.render_table_figures`), while this process
    computes the rest of the tables; then the outer air's figure is drawn here if the worker
    still runs, else there (the split that ends the two processes together on an idle
    machine), and leaves them all in :attr:`rendered_figures`
    (``{file name: (PNG bytes, caption)}`` in the report's order, empty otherwise) for
    :func:`~skfem_narrowgap.paper.figures.write_figures`.
    """

    def __init__(self, progress, total: int):
        self.total, self.done = total, 0
        self.render_figures = False
        self.rendered_figures: dict[str, tuple[bytes, str]] = {}
        if progress is None or isinstance(progress, bool):
            self._say = None
            self._bar = Progress(bool(progress), "narrowgap reproduce", total=total)
        elif callable(progress):
            self._say, self._bar = progress, None
        else:
            raise TypeError(f"progress must be True, False, None or a callable(str), got "
                            f"{progress!r}")

    def say(self, message: str) -> None:
        """A message inside the current stage."""
        if self._bar is None:
            self._say(message)
        else:
            self._bar.note(message)

    def start(self, k: int) -> None:
        """Stage ``k`` (0-based index into :data:`STAGES`) begins."""
        self.say(f"stage {k + 1}/{len(STAGES)}: {STAGES[k]}")

    def end(self, k: int) -> None:
        """Stage ``k`` is done."""
        self.done = k + 1
        if self._bar is not None:
            self._bar(self.done, self.total)

    def close(self) -> None:
        """The run is over (the bar, if any, is closed)."""
        if self._bar is not None:
            self._bar.close()


def figure3_data(s_values=(0.5, 10.0, 100.0), n: int = 201) -> dict:
    """``|u(z)| / max |u|`` across the gap for the shear wave numbers of figure 3."""
    z = np.linspace(0.0, 1.0, n)
    out = {"z": z, "profiles": {}}
    for s in s_values:
        u = np.abs(velocity_profile(z, s))
        out["profiles"][f"{s:g}"] = u / u.max()
    return out


def _summary(results: dict) -> list[dict]:
    t1 = {r["h0_mm"]: r for r in results["table1"]}
    t2 = {r["h0_mm"]: r for r in results["table2"]}
    items = []

    def add(quantity, paper, ours, note="", source=""):
        diff = None if paper is None or ours is None else 100 * (ours - paper) / paper
        items.append({"quantity": quantity, "paper": paper, "ours": ours,
                      "difference_pct": diff, "note": note, "paper_source": source})

    add("Table I added mass at 3 mm (kg)", QUOTED["translating_added_mass_3mm_kg"],
        t1[3.0]["added_mass_kg"], "from the phase-resonance shift",
        "quoted in the text (section 3.1)")
    add("Table II added inertia at 3 mm (kg m^2)", QUOTED["rotating_added_inertia_3mm_kgm2"],
        t2[3.0]["added_inertia_kgm2"], "from the phase-resonance shift",
        "quoted in the text (section 3.2)")
    for tname, t, meas in (("I", t1, TABLE_I), ("II", t2, TABLE_II)):
        for h0_mm, f, xi in (meas[0], meas[-1]):
            r = t[float(h0_mm)]
            add(f"Table {tname} f_n at {h0_mm} mm (Hz), measured", f, r["f_phase_hz"],
                "model: phase resonance", f"measured (Table {tname})")
            add(f"Table {tname} ξ at {h0_mm} mm (%), measured", xi, r["xi_eig_pct"],
                "model: complex eigenvalue", f"measured (Table {tname})")
    fp = {r["h0_mm"]: r for r in results.get("flexible_panel", [])}
    for h0_mm, quoted_mass in sorted(QUOTED_ADDED_MASS_KG.items(), reverse=True):
        if float(h0_mm) in fp:
            add(f"Flexible panel generalized added mass at {h0_mm} mm (kg)", quoted_mass,
                fp[float(h0_mm)]["added_mass_kg"], "unit mean-square mode, 16 x 16",
                "the paper's finite element model (section 4.4)")
    for r in results.get("table3", []):
        add(f"Table III mode {r['mode']} (Hz), Blevins", r["blevins_hz"], r["exact_hz"],
            "ours: exact Levy solution", "Blevins's handbook formula (Table III)")
        add(f"Table III mode {r['mode']} (Hz), B2000 16x16", r["b2000_hz"], r["fe_hz"],
            "ours: BFS 16 x 16", "the paper's B2000 shell model, 16 x 16 (Table III)")
    return items


def _flexible_rows(say: Callable[[str], None] | None, executor: Executor | None
                   ) -> list[dict]:
    """The flexible-panel sweep with the validity warnings of each gap (at f1)."""
    rows = flexible_panel_sweep(progress=say, executor=executor)
    for r in rows:
        r["validity_warnings"] = check_validity(2 * np.pi * r["f1_hz"], r["h0_mm"] * 1e-3,
                                                FLEXIBLE_PANEL["ly"], PAPER_AIR, warn=False)
    return rows


def default_workers() -> int:
    """Processes for :func:`compute`: 2 where the machine has two cores or more, else 1."""
    return 2 if (os.cpu_count() or 1) >= 2 else 1


def compute(n_sweep: int = 30, progress: bool | Callable[[str], None] | None = False,
            workers: int | None = None) -> dict:
    """Every benchmark of :func:`~skfem_narrowgap.paper.reproduce.run`, writing nothing.

    Parameters
    ----------
    n_sweep : int
        Number of gap widths in the model curves of figures 5, 6, 8, 9 (>= 2).
    progress : bool, None or callable(str)
        As for :func:`~skfem_narrowgap.paper.reproduce.run`: one report per stage (all of
        :data:`STAGES` but the last, the writing) and messages inside the stages.
    workers : int, optional
        1: everything in this process; 2: the sweeps (stages 4-6) on a worker process of
        the study layer while this one computes the tables (module docstring). Default
        :func:`default_workers`.

    Returns
    -------
    dict
        The content of ``results.json`` without ``meta["run_time_s"]`` and
        ``meta["figures"]``.
    """
    stages = progress if isinstance(progress, Stages) else Stages(progress, len(STAGES) - 1)
    n_sweep = check_n_sweep(n_sweep)
    workers = default_workers() if workers is None else workers
    if isinstance(workers, bool) or workers not in (1, 2):
        raise ValueError(f"workers must be 1 or 2 (processes), got {workers!r}")
    results: dict = {"meta": {"version": __version__, "units": "SI",
                              "time_convention": "exp(i omega t)"}}
    if workers == 1:
        _tables(results, stages)
        results.update(_sweeps(n_sweep, stages, None))
    else:
        _in_parallel(results, stages, n_sweep)
    results["summary"] = _summary(results)
    return results


def _in_parallel(results: dict, stages: Stages, n_sweep: int) -> None:
    """Stages 1-3 (the tables) here while the sweeps (stages 4-6) run on one worker process
    of the study layer, their studies driven from a thread of this process (which only waits
    for their points); then the sweeps' stages reported, in the order of :data:`STAGES`.

    On an error or Ctrl-C here, the pool is shut down first (the points not started are
    cancelled, so the sweeps' thread ends within one point), then the thread is joined."""
    say = stages.say
    say("stages 4-6 (the studies of the flexible panel and of the model curves) run on a "
        "worker process while stages 1-3 (the tables) run here")
    render = stages.render_figures
    with ThreadPoolExecutor(1, thread_name_prefix="narrowgap-sweeps") as thread, \
            process_pool(1) as pool:
        sweeps = thread.submit(_sweeps_and_figures, n_sweep, pool, render)
        worker_figures = []  # the tables' figures drawn on the worker process

        def validated(res: dict) -> None:
            if render:
                worker_figures.append(pool.submit(
                    render_table_figures, {k: res[k] for k in VALIDATION_FIGURE_KEYS}))

        _tables(results, stages, validated)
        # the outer air's figure: drawn here while the worker still runs, or there (where
        # matplotlib is loaded already) if it has nothing left to do
        tables: dict = {}
        if render:
            outer = {"outer_air": results["outer_air"]}
            if sweeps.done() and all(f.done() for f in worker_figures):
                worker_figures.append(pool.submit(render_table_figures, outer))
            else:
                tables = render_table_figures(outer)
        if not sweeps.done():
            say("waiting for stages 4-6 on the worker process")
        out, drawn = sweeps.result()
        for f in worker_figures:
            drawn.update(f.result())
        results.update(out)
    if drawn:
        say(f"{len(drawn)} figures drawn on the worker process, {len(tables)} here")
    everything = {**drawn, **tables}
    stages.rendered_figures = ({name: everything[name] for name in FIGURE_FILES
                                if name in everything} if drawn else {})
    for k in SWEEP_STAGES:
        say(f"stage {k + 1}/{len(STAGES)}: {STAGES[k]}: done on the worker process")
        for line in _stage_lines(k, results):
            say(line)
        stages.end(k)


def _sweeps_and_figures(n_sweep: int, pool: Executor, render: bool
                        ) -> tuple[dict, dict[str, tuple[bytes, str]]]:
    """The sweeps (stages 4-6) on ``pool``, then, if ``render``, their figures drawn there
    too: (the sweeps' results, ``{file name: (PNG bytes, caption)}``)."""
    out = _sweeps(n_sweep, Stages(None, 0), pool)
    if not render:
        return out, {}
    figures = pool.submit(render_sweep_figures, {k: out[k] for k in SWEEP_KEYS})
    return out, figures.result()


def _tables(results: dict, stages: Stages,
            validated: Callable[[dict], None] | None = None) -> None:
    """Stages 1-3 (Tables I and II, Table III) into ``results``; ``validated(results)``
    called once the validation is in it (before Table III)."""
    say = stages.say
    stages.start(0)
    results["table1"] = table1(progress=say)
    results["table2"] = table2(progress=say)
    stages.end(0)
    stages.start(1)
    for key, kind in (("table1", "translating"), ("table2", "rotating")):
        with warnings.catch_warnings():  # the series rows list the same validity warnings
            warnings.simplefilter("ignore", ModelValidityWarning)
            fe_rows = phase_and_eigenvalue_table(
                kind, gap_load_factory=fe_gap_load_factory(kind, **FE_GAP),
                progress=lambda m: say(f"{m}, finite element gap"))
        for row, fe in zip(results[key], fe_rows, strict=True):
            for k in FE_KEYS:
                row[f"{k.removesuffix('_hz').removesuffix('_pct')}_fe"
                    + ("_hz" if k.endswith("_hz") else "_pct")] = fe[k]
    # not the paper's model; the outer faces and the end-corrected gaps built once for both
    faces = outer_faces()
    lengthened = {kind: end_corrected(kind) for kind in faces}
    results["outer_air"] = outer_air_study(
        {k: results[k] for k in ("table1", "table2")}, progress=say, faces=faces,
        lengthened=lengthened)
    say("validation: each rig's suspension identified at its widest gap, the other gaps "
        "predicted")
    results["validation"] = validation(faces=faces, lengthened=lengthened)
    if validated is not None:
        validated(results)
    stages.end(1)
    stages.start(2)
    results["table3"] = [{**r, "label": list(r["label"]),
                          "fe_hz_by_mesh": {str(n): f for n, f in r["fe_hz_by_mesh"].items()}}
                         for r in table3()]
    stages.end(2)


def _stage_lines(k: int, out: dict) -> list[str]:
    """The summary lines of sweep stage ``k`` (an index into :data:`STAGES`) from its rows."""
    if k == 3:
        return ["launch ascent at 3 mm: " + ", ".join(
            f"{r['p0_pa']:.4g} Pa: xi = {r['xi_pct']:.3g} % ({r['xi_slip_pct']:.3g} % "
            f"with slip)" for r in out["launch_ascent"])]
    if k == 4:
        rows = out["flexible_refinement"]
        return [f"mesh convergence: n = {n} done ({i + 1}/{len(FLEXIBLE_REFINEMENT)}), f1 = "
                + ", ".join(f"{r['f1_hz']:.5g} Hz at {r['h0_mm']:g} mm" for r in rows
                            if r["n_elements"] == n)
                for i, n in enumerate(FLEXIBLE_REFINEMENT)]
    return []


def _sweeps(n_sweep: int, stages: Stages, executor: Executor | None) -> dict:
    """Stages 4-6: the flexible panel's studies and the model curves' studies, their points
    on ``executor`` (None: here): ``{"flexible_panel", "launch_ascent",
    "flexible_refinement", "figure3", "figures_5_6", "figures_8_9"}``."""
    say = stages.say
    out: dict = {}
    stages.start(3)
    out["flexible_panel"] = _flexible_rows(say, executor)
    out["launch_ascent"] = ascent_pressure_sweep(executor=executor)
    for line in _stage_lines(3, out):
        say(line)
    stages.end(3)
    stages.start(4)
    out["flexible_refinement"] = mesh_refinement((3, 10), FLEXIBLE_REFINEMENT,
                                                 executor=executor)
    for line in _stage_lines(4, out):
        say(line)
    stages.end(4)
    stages.start(5)
    out["figure3"] = figure3_data()
    h0 = np.geomspace(2.5e-3, 60e-3, n_sweep)
    for kind, key in (("translating", "figures_5_6"), ("rotating", "figures_8_9")):
        say(f"model curves over gap width: {kind} panel ({n_sweep} gaps)")
        out[key] = gap_sweep(kind, h0, executor=executor)
    stages.end(5)
    return out


def check_n_sweep(n_sweep) -> int:
    """``n_sweep`` as an int; ValueError unless it is an integer >= 2 (a bool is not)."""
    if isinstance(n_sweep, bool) or not isinstance(n_sweep, int | np.integer) or n_sweep < 2:
        raise ValueError(f"n_sweep must be an integer >= 2 (gap widths in the model curves), "
                         f"got {n_sweep!r}")
    return int(n_sweep)
