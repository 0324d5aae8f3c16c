"""The outputs of ``narrowgap study``: the table (CSV, JSON), a short report and plots.

:func:`write_outputs` writes into the results directory

* ``table.csv``, ``table.json``: the tidy table
  (:class:`~skfem_narrowgap.study.table.StudyTable`);
* ``report.md``: what was computed, the fixed values, every mode of every point (its
  frequency, damping ratio and added mass; for a rigid panel its characteristics), the
  failed points with their errors, and the warnings; any table, also one whose every
  point failed;
* ``first_mode_vs_<parameter>.png`` (matplotlib, the ``figures`` extra): for modes the
  first mode's frequency and damping ratio against each swept parameter, one line per
  combination of the others; for a rigid panel the eigenfrequency and its damping ratio.
  Points that are not a grid of the swept values (``grid = "zip"``, a list of points) give
  one plot, the points joined in their order: against the first swept parameter when it
  is monotonic over the points, else against the point index (``first_mode_vs_point.png``);
  the axis label says which. Parameters in m, Pa, Hz or s are labelled with an SI prefix
  (``h0 (mm)``, ticks ``2 2.5 3``). For a harmonic response ``response.png``, ``|w|`` per
  unit load at the first plate point against the frequency, one line per point.

SI units; damping ratios as fractions in the table and in percent in the report.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..tables import format_value
from .result import StudyResult
from .table import StudyTable

__all__ = ["write_outputs", "write_report", "write_plots", "describe_task", "parameter_label",
           "axis_label",
           "axis_label", "FIRST_ROW_COLUMNS", "RESULT_COLUMNS"]

#: Per task kind: the table's columns of the first mode (frequency, damping ratio), the
#: rows that hold it, and their titles.
FIRST_ROW_COLUMNS = {
    "modes": ("frequency_hz", "damping_ratio", {"mode": 0},
              "first mode f = |omega|/2 pi (Hz)", "damping ratio Im omega/|omega| (%)"),
    "rigid": ("f_eig_hz", "xi_eig", {},
              "eigenfrequency |omega_e|/2 pi (Hz)", "damping ratio xi_eig (%)"),
}

#: Per task kind: the table's columns in the report's results, their titles and the factor
#: (damping ratios in percent); every row of a done point is listed (all its modes).
RESULT_COLUMNS = {
    "modes": (("mode", "mode", 1.0), ("frequency_hz", "f = |omega|/2 pi (Hz)", 1.0),
              ("damping_ratio", "damping ratio Im omega/|omega| (%)", 100.0),
              ("added_mass_kg", "added mass (kg)", 1.0)),
    "rigid": (("f_eig_hz", "eigenfrequency |omega_e|/2 pi (Hz)", 1.0),
              ("xi_eig", "damping ratio xi_eig (%)", 100.0),
              ("added_mass", "added mass (kg, or kg m^2)", 1.0)),
}

#: Units of the parameter names' suffixes (``pressure_pa`` -> Pa), for legends.
UNIT_SUFFIXES = (("_kg_m3", "kg/m^3"), ("_kg_m2", "kg/m^2"), ("_n_m", "N/m"),
                 ("_pa", "Pa"), ("_hz", "Hz"), ("_kg", "kg"), ("_k", "K"), ("_m", "m"),
                 ("_s", "s"))

#: Fixed values of a study file that say how it is built, not what it is (left out).
INTERNAL_KEYS = ("what",)


def _kind(result: StudyResult) -> str:
    return str(getattr(result.study.task, "kind", "custom"))


def _swept(result: StudyResult) -> list[str]:
    """The parameters with more than one value."""
    names = result.study.parameter_names
    return [n for n in names if len({repr(p.get(n)) for p in result.study.points}) > 1]


def _select(table: StudyTable, **values) -> StudyTable:
    """``table.where(**values)``, or no rows when a column is missing (no point done)."""
    if any(name not in table.names for name in values):
        return StudyTable({n: [] for n in table.names})
    return table.where(**values)


def parameter_label(name: str, value) -> str:
    """``pressure_pa``, 101325.0 -> ``"pressure = 101325 Pa"``: the unit of the name's suffix
    after the value (SI), numbers to 6 digits."""
    for suffix, unit in UNIT_SUFFIXES:
        if name.endswith(suffix) and len(name) > len(suffix):
            return f"{name[:-len(suffix)]} = {format_value(value)} {unit}"
    return f"{name} = {format_value(value)}"


def _ranges(points: list[int]) -> str:
    """[0, 1, 2, 5] -> '0-2, 5'."""
    out, start = [], None
    for j, i in enumerate(points):
        if start is None:
            start = i
        if j + 1 == len(points) or points[j + 1] != i + 1:
            out.append(str(start) if start == i else f"{start}-{i}")
            start = None
    return ", ".join(out)


def _cell(value) -> str:
    """A value for a report cell: numbers to 6 digits, text as it is, lists and tables of
    numbers the same way."""
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_cell(v) for v in value) + "]"
    if isinstance(value, dict):
        return ", ".join(f"{k} = {_cell(v)}" for k, v in value.items()) or "-"
    return format_value(value)


def describe_task(request: dict) -> str:
    """A task's request as one line: ``modes: n_modes = 3, tol = 1e-10`` (unset and false
    options left out, long lists as their count and range, a load by its type)."""
    if not isinstance(request, dict):
        return str(request)
    parts = []
    for key, value in request.items():
        if key == "kind" or value is None or value is False:
            continue
        if isinstance(value, dict) and "type" in value:
            fields = {k: v for k, v in value.items() if k != "type"}
            value = f"{str(value['type']).rsplit('.', 1)[-1]}({_cell(fields)})"
        elif (isinstance(value, list) and len(value) > 4
              and all(isinstance(v, int | float) for v in value)):
            value = f"{len(value)} values from {format_value(min(value))} to " \
                    f"{format_value(max(value))}"
        else:
            value = _cell(value)
        parts.append(f"{key} = {value}")
    kind = request.get("kind", "task")
    return f"{kind}: {', '.join(parts)}" if parts else str(kind)


def _header_md(result: StudyResult, fixed: dict | None) -> list[str]:
    study = result.study
    n = len(result.records)
    done = sum(r["status"] == "done" for r in result.records)
    task = study.task.request() if hasattr(study.task, "request") else {}
    lines = [f"# Study: {study.name}", "",
             f"{n} points: {done} done, {n - done} failed; {result.computed} computed in "
             f"this run ({result.seconds:.3g} s), {result.skipped} from an earlier run.", "",
             f"Task: {describe_task(task)}", "",
             "SI units; time dependence exp(i omega t); damping ratios Im omega / |omega| "
             "(percent below, fractions in the table).", ""]
    shown = {k: v for k, v in (fixed or {}).items()
             if v is not None and k not in INTERNAL_KEYS}
    if shown:
        lines += ["## Fixed values", "", "| key | value |", "|---|---|"]
        lines += [f"| {k} | {_cell(v)} |" for k, v in shown.items()]
        lines.append("")
    return lines


def _results_md(result: StudyResult) -> list[str]:
    """The results section: every row of a done point (all its modes, or the rigid panel's
    characteristics), one row per failed point; any table (no point done included)."""
    table, kind, params = result.table, _kind(result), result.study.parameter_names
    lines = ["## Results", ""]
    if kind not in RESULT_COLUMNS:
        return lines + [f"{len(table)} rows in table.csv (columns: {', '.join(table.names)}).",
                        ""]
    shown = [c for c in RESULT_COLUMNS[kind] if c[0] in table.names]
    head = ["point", *params, *(t.replace("|", "\\|") for _, t, _ in shown)]
    if not shown:
        head.append("status")
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in table.rows():
        done = row["status"] == "done"
        cells = []
        for name, _, factor in shown:
            v = row[name]
            if not done:
                cells.append("failed")
            elif isinstance(v, int | float) and not isinstance(v, bool) and factor != 1.0:
                cells.append(format_value(factor * v, ".4g"))
            else:
                cells.append(format_value(v))
        if not shown:  # no point done: no task columns
            cells = [row["status"]]
        lines.append("| " + " | ".join([str(row["point"]),
                                        *[format_value(row[p]) for p in params],
                                        *cells]) + " |")
    return lines + [""]


def _failures_md(result: StudyResult) -> list[str]:
    failures = result.failures
    if not failures:
        return []
    lines = ["## Failed points", "",
             "A re-run of the same study into this directory computes these again "
             "(and only these).", ""]
    for f in failures:
        lines.append(f"* point {f['point']} `{f['params']}` (key {f['key']}): "
                     f"{f['error_type']}: {f['error']}"
                     + (f"; traceback in failed/{f['key']}.json"
                        if result.directory is not None else ""))
    return lines + [""]


def _warnings_md(result: StudyResult) -> list[str]:
    warns: dict[str, list[int]] = {}  # message -> the points that gave it
    for i, r in enumerate(result.records):
        for w in r.get("warnings") or []:
            warns.setdefault(w, []).append(i)
    if not warns:
        return []
    return (["## Warnings", ""]
            + [f"* point{'s' if len(at) > 1 else ''} {_ranges(at)}: {w}"
               for w, at in warns.items()] + [""])


def write_report(result: StudyResult, path: Path, fixed: dict | None = None,
                 plots: list[Path] | None = None, plot_note: str = "") -> Path:
    """Write the markdown report of ``result`` to ``path`` (module docstring); returns it.

    SI units, time dependence ``exp(i omega t)``; damping ratios ``Im omega / |omega|`` in
    percent. ``fixed``: the values every point shares (listed); ``plots``: PNG files to link;
    ``plot_note``: why there are none.
    """
    lines = (_header_md(result, fixed) + _results_md(result) + _failures_md(result)
             + _warnings_md(result))
    if plots:
        lines += ["## Plots", ""] + [f"![{p.stem}]({p.name})" for p in plots] + [""]
    elif plot_note:
        lines += ["## Plots", "", plot_note, ""]
    path.write_text("\n".join(lines), encoding="utf-8")
    return path


def _numeric(values) -> bool:
    return all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)


def _response_plot(plt, result: StudyResult, directory: Path) -> list[Path]:
    """A harmonic study: ``|w|`` per unit load at plate 0, point 0, one line a point."""
    table = result.table
    cols = [n for n in table.names if n.startswith("transfer_w0_p0_abs_")]
    if not cols:
        return []
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    for i, p in enumerate(result.study.points):
        sub = _select(table, point=i, status="done")
        if len(sub):
            ax.semilogy(sub.column("frequency_hz"), sub.column(cols[0]),
                        label=", ".join(parameter_label(k, v) for k, v in p.items()))
    unit = cols[0].removeprefix("transfer_w0_p0_abs_").replace("_per_", "/")
    ax.set_xlabel("frequency f (Hz)")
    ax.set_ylabel(f"|w| per unit load at plate 0, point 0 ({unit})")
    ax.grid(True, which="both", lw=0.3)
    if len(result.study.points) <= 12:
        ax.legend(fontsize=8)
    fig.suptitle(result.study.name)
    path = directory / "response.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return [path]


#: SI prefixes of the axis labels (power of ten -> prefix).
SI_PREFIXES = {-9: "n", -6: "μ", -3: "m", 0: "", 3: "k", 6: "M", 9: "G"}
#: Units an axis label takes an SI prefix for (``h0 (mm)``, ``pressure (kPa)``).
PREFIXED_UNITS = ("m", "Pa", "Hz", "s")


def axis_label(name: str, values=()) -> tuple[str, float]:
    """The axis label of parameter ``name`` and the factor its values are divided by for the
    tick labels: ``h0_m`` over 2-4 mm -> ``("h0 (mm)", 1e-3)``, ``pressure_pa`` up to 101325
    Pa -> ``("pressure (kPa)", 1e3)``, ``temperature_k`` -> ``("temperature (K)", 1.0)``;
    a name without a unit suffix is its own label (factor 1). The prefix is the one that
    brings the largest ``|value|`` into [1, 1000) (m, Pa, Hz and s only)."""
    for suffix, unit in UNIT_SUFFIXES:
        if name.endswith(suffix) and len(name) > len(suffix):
            scale = 1.0
            big = max((abs(v) for v in values if _numeric([v]) and v != 0), default=0.0)
            if unit in PREFIXED_UNITS and big > 0:
                power = min(9, max(-9, 3 * math.floor(math.log10(big) / 3)))
                scale = 10.0 ** power
                unit = SI_PREFIXES[power] + unit
            return f"{name[:-len(suffix)]} ({unit})", scale
    return name, 1.0


def _is_grid(result: StudyResult, swept: list[str]) -> bool:
    """Whether the points are every combination of the swept parameters' values (a grid),
    not values that vary together (a zipped list, a list of points)."""
    points = result.study.points
    combos = {tuple(repr(p.get(n)) for n in swept) for p in points}
    count = 1
    for n in swept:
        count *= len({repr(p.get(n)) for p in points})
    return len(combos) == count


def _monotonic(values: list) -> bool:
    """Numbers that strictly increase or strictly decrease."""
    if not _numeric(values) or len(values) < 2:
        return False
    steps = [b - a for a, b in zip(values[:-1], values[1:], strict=True)]
    return all(d > 0 for d in steps) or all(d < 0 for d in steps)


def _set_number_axis(ax, label: str, scale: float, log: bool) -> None:
    """A numeric x axis: the label, tick labels of the values divided by ``scale`` (short:
    ``2.25`` for 2.25 mm), at most 7 ticks on a linear axis."""
    from matplotlib.ticker import FuncFormatter, MaxNLocator, NullFormatter

    if log:
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())
    else:
        ax.xaxis.set_major_locator(MaxNLocator(nbins=6))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v / scale:.4g}"))
    ax.set_xlabel(label)


def _label_axes(ylabels: dict, xlabel: str, scale: float, values, categories) -> None:
    """Label and grid the axes (``{ax: y label}``): a number axis over ``values`` (ticks
    divided by ``scale``, logarithmic beyond a ratio of 20), else the ``categories`` at
    0, 1, ..., else integer ticks (the point index)."""
    from matplotlib.ticker import MaxNLocator

    for ax, ylabel in ylabels.items():
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", lw=0.3)
        if values is not None:
            _set_number_axis(ax, xlabel, scale,
                             min(values) > 0 and max(values) / min(values) > 20)
        elif categories is not None:
            ax.set_xlabel(xlabel)
            ax.set_xticks(range(len(categories)), [str(c) for c in categories])
        else:
            ax.xaxis.set_major_locator(MaxNLocator(nbins=8, integer=True))
            ax.set_xlabel(xlabel)


def _first_mode_plot(plt, result: StudyResult, first, x: str, directory: Path) -> Path:
    """The first mode's frequency and damping against the swept parameter ``x``, one line per
    combination of the other parameters (a grid)."""
    fcol, xcol, _, ftitle, xtitle = FIRST_ROW_COLUMNS[_kind(result)]
    others = [p for p in result.study.parameter_names if p != x]
    groups: dict[tuple, list[int]] = {}
    for j, row in enumerate(first.rows()):
        groups.setdefault(tuple(row[p] for p in others), []).append(j)
    xs_all = [p[x] for p in result.study.points]
    numeric = _numeric(xs_all)
    cats = list(dict.fromkeys(xs_all))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    xvals = first.column(x)
    fv, xv = first.column(fcol), first.column(xcol)
    for g, idx in groups.items():
        xs = [xvals[j] if numeric else cats.index(xvals[j]) for j in idx]
        order = sorted(range(len(idx)), key=lambda k: xs[k])
        label = ", ".join(parameter_label(p, v) for p, v in zip(others, g, strict=True)) or None
        a1.plot([xs[k] for k in order], [fv[idx[k]] for k in order], "o-", ms=4, label=label)
        a2.plot([xs[k] for k in order], [100 * xv[idx[k]] for k in order], "o-", ms=4,
                label=label)
    text, scale = axis_label(x, xs_all)
    _label_axes({a1: ftitle, a2: xtitle}, text, scale, xs_all if numeric else None,
                None if numeric else cats)
    for ax in (a1, a2):
        if len(groups) > 1 and len(groups) <= 12:
            ax.legend(fontsize=8)
    fig.suptitle(f"{result.study.name}: first mode against {x}")
    path = directory / f"first_mode_vs_{x}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _points_plot(plt, result: StudyResult, first, swept: list[str], directory: Path) -> Path:
    """Points that are not a grid (a zipped list): the first mode's frequency and damping
    joined in the points' order, against the first swept parameter when it is monotonic
    over the points (``first_mode_vs_<parameter>.png``), else against the point index
    (``first_mode_vs_point.png``); the axis label names the parameters that vary with it."""
    fcol, xcol, _, ftitle, xtitle = FIRST_ROW_COLUMNS[_kind(result)]
    x0 = swept[0]
    xs_all = [p[x0] for p in result.study.points]
    along = _monotonic(xs_all)
    rows = sorted(first.rows(), key=lambda r: r["point"])
    xs = [r[x0] if along else r["point"] for r in rows]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    a1.plot(xs, [r[fcol] for r in rows], "o-", ms=4)
    a2.plot(xs, [100 * r[xcol] for r in rows], "o-", ms=4)
    if along:
        text, scale = axis_label(x0, xs_all)
        with_it = ", ".join(swept[1:])
        text += f"; {with_it} {'vary' if len(swept) > 2 else 'varies'} with it, point by point"
    else:
        text, scale = f"point, in order ({', '.join(swept)} vary together)", 1.0
    _label_axes({a1: ftitle, a2: xtitle}, text, scale, xs_all if along else None, None)
    name = x0 if along else "point"
    fig.suptitle(f"{result.study.name}: first mode against {x0}" if along else
                 f"{result.study.name}: first mode at each point ({x0} not monotonic)")
    path = directory / f"first_mode_vs_{name}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_plots(result: StudyResult, directory: Path) -> list[Path]:
    """Write the PNG plots of ``result`` into ``directory`` (module docstring); returns the
    files (none when nothing is swept or no point is done).

    Frequencies in Hz (``|omega| / 2 pi``, ``exp(i omega t)``), damping ratios in percent,
    the swept parameters in their SI units. Raises ``ImportError`` when matplotlib is not
    installed.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    kind = _kind(result)
    if kind == "harmonic":
        return _response_plot(plt, result, directory)
    if kind not in FIRST_ROW_COLUMNS:
        return []
    where = FIRST_ROW_COLUMNS[kind][2]
    first = _select(result.table, status="done", **where)
    if not len(first):
        return []
    swept = _swept(result)
    if len(swept) > 1 and not _is_grid(result, swept):
        return [_points_plot(plt, result, first, swept, directory)]
    return [_first_mode_plot(plt, result, first, x, directory) for x in swept]


def _no_plot_note(result: StudyResult) -> str:
    """Why there are no plots."""
    if not any(r["status"] == "done" for r in result.records):
        return "no plots: no point is done"
    if _kind(result) == "harmonic":
        return "no plots: the harmonic response has no plate points (plate_points_m) to plot"
    if _kind(result) not in FIRST_ROW_COLUMNS:
        return "no plots: the task is not one the report knows how to plot"
    return "no plots: nothing is swept"


def write_outputs(result: StudyResult, directory=None, fixed: dict | None = None,
                  plots: bool = True) -> dict[str, object]:
    """Write the table, the report and the plots of ``result`` into ``directory`` (default
    the results directory; required for a study run without ``out``). SI units, time
    dependence ``exp(i omega t)``.

    Returns
    -------
    dict
        ``table_csv``, ``table_json``, ``report`` (paths), ``plots`` (list of paths) and
        ``plot_note`` (why there are no plots, or empty).
    """
    if directory is None and result.directory is None:
        raise ValueError("write_outputs needs a directory: the study ran without out=")
    directory = Path(result.directory if directory is None else directory)
    directory.mkdir(parents=True, exist_ok=True)
    table: StudyTable = result.table
    csv_path = table.to_csv(directory / "table.csv")
    json_path = table.to_json(directory / "table.json")
    pngs: list[Path] = []
    note = ""
    if plots:
        try:
            pngs = write_plots(result, directory)
        except ImportError:
            note = ('no plots: matplotlib is not installed (pip install '
                    '"skfem-narrowgap[figures]")')
        if not pngs and not note:
            note = _no_plot_note(result)
    report = write_report(result, directory / "report.md", fixed, pngs, note)
    return {"table_csv": csv_path, "table_json": json_path, "report": report,
            "plots": pngs, "plot_note": note}
