"""``narrowgap reproduce``: every table and figure of the paper the code can compute, with the
paper's numbers beside ours, written to a directory as JSON, CSV, PNG and a Markdown report.

Outputs are never lost or mixed (:func:`run`): everything is written to a temporary directory
beside the target and moved into place only when the whole run has succeeded, with a manifest
(:data:`MANIFEST`) listing the files written, by which a later run recognises them as a
previous reproduction's and replaces them as a whole. A directory holding files that no
reproduction wrote is refused unless ``overwrite=True``.
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
import shutil
import signal
import sys
import tempfile
import threading
import time
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .. import __version__
from .._checks import ModelValidityWarning
from ..physics.gas import PAPER_AIR
from ..physics.parameters import check_validity
from ..physics.profiles import velocity_profile
from ..solvers.progress import Progress
from .data import FLEXIBLE_PANEL, QUOTED, ROTATING_PANEL, TABLE_I, TABLE_II, TRANSLATING_PANEL
from .experiments import fe_gap_load_factory, gap_sweep, table1, table2
from .flexible_panel import QUOTED_ADDED_MASS_KG, flexible_panel_sweep, mesh_refinement
from .table3 import table3

__all__ = ["run", "compute", "OutputDirectoryError", "MANIFEST", "STAGES"]

#: The finite element gap of Tables I and II: 16 x 16 biquadratic elements, open edges.
FE_GAP = {"n_elements": 16, "element": "Q2"}
#: Meshes (elements per side, plate and gap) of the flexible-panel convergence check.
FLEXIBLE_REFINEMENT = (16, 32)
#: Results of the finite element gap added to each row with the suffix ``_fe``.
FE_KEYS = ("f_phase_hz", "f_eig_hz", "xi_eig_pct")

#: The manifest a reproduction writes into its directory: the names of the files it wrote.
MANIFEST = "narrowgap-manifest.json"
#: What the manifest's ``written_by`` starts with.
_WRITER = "skfem-narrowgap reproduce"
#: Prefix of a temporary directory made inside the target (see :func:`_make_tmp`).
_TMP_INSIDE = ".narrowgap-tmp-"
#: Data files of every reproduction (figures come on top, when matplotlib is installed).
DATA_FILES = ("results.json", "report.md", "table1.csv", "table2.csv", "table3.csv",
              "flexible_panel.csv")
#: The figures, in the order of the report.
FIGURE_FILES = ("fig3_velocity_profiles.png", "fig5_translating_frequency.png",
                "fig6_translating_damping.png", "fig8_rotating_frequency.png",
                "fig9_rotating_damping.png", "fig11_flexible_frequency.png",
                "fig12_flexible_damping.png", "fig13_flexible_shear_wave_number.png")

#: The stages of :func:`run`, one progress report each.
STAGES = (
    "Tables I and II: rigid panels, series solution",
    "Tables I and II: rigid panels, finite element gap "
    f"({FE_GAP['n_elements']} x {FE_GAP['n_elements']} {FE_GAP['element']})",
    "Table III: vacuum modes of the flexible panel (16, 32, 64 elements and Levy exact)",
    "flexible panel (section 4.4): first coupled mode against gap width, 16 x 16",
    f"flexible panel: mesh convergence at 3 and 10 mm, n = {FLEXIBLE_REFINEMENT}",
    "figure 3 and the model curves of figures 5, 6, 8, 9",
    "figures, CSV, JSON and report.md",
)


class OutputDirectoryError(ValueError):
    """The output directory holds files that no reproduction wrote (and ``overwrite`` is off).

    Attributes
    ----------
    out : Path
        The directory.
    foreign : list of str
        The names of the entries that no reproduction wrote.
    """

    def __init__(self, out: Path, foreign: list[str]):
        self.out, self.foreign = out, sorted(foreign)
        super().__init__(self.describe())

    def describe(self, out_name: str = "out", overwrite_name: str = "overwrite=True") -> str:
        """The message, naming the options as ``out_name`` and ``overwrite_name``."""
        shown = ", ".join(self.foreign[:4])
        if len(self.foreign) > 4:
            shown += f" and {len(self.foreign) - 4} more"
        return (f"{out_name} {str(self.out)!r} holds files that no reproduction wrote "
                f"({shown}): choose a new or empty directory (or one holding a previous "
                f"reproduction), or pass {overwrite_name} to write into it anyway (files of "
                "the same names are replaced, the others kept)")


class _Stages:
    """Progress of :func:`run`: one report per stage, messages inside a stage.

    ``progress`` True: :class:`~skfem_narrowgap.solvers.progress.Progress` (a tqdm bar on a
    terminal, plain lines in a log); False or None: silent; a callable(str): called with
    each message.
    """

    def __init__(self, progress, total: int):
        self.total, self.done = total, 0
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
        if self._bar is not None:
            self._bar.close()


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


def figure3_data(s_values=(0.5, 10.0, 100.0), n: int = 201) -> dict:
    """|u(z)| / max |u| across the gap for the shear wave numbers of figure 3."""
    z = np.linspace(0.0, 1.0, n)
    out = {"z": z, "profiles": {}}
    for s in s_values:
        u = np.abs(velocity_profile(z, s))
        out["profiles"][f"{s:g}"] = u / u.max()
    return out


def _plt():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    return plt


def _max_rel_diff(a, b) -> float:
    """Largest |a/b - 1| where both are defined (NaN entries skipped)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ok = np.isfinite(a) & np.isfinite(b)
    return float(np.max(np.abs(a[ok] / b[ok] - 1))) if ok.any() else 0.0


def _figures(out: Path, results: dict, say: Callable[[str], None]) -> list[tuple[str, str]]:
    """Write the PNG figures into ``out``; return (file name, caption) pairs."""
    plt = _plt()
    if plt is None:
        say("matplotlib is not installed: figures skipped "
            "(pip install 'skfem-narrowgap[figures]')")
        return []
    written = []

    def save(fig, name, caption):
        fig.tight_layout()
        fig.savefig(out / name, dpi=120)
        plt.close(fig)
        written.append((name, caption))

    f3 = results["figure3"]
    fig, ax = plt.subplots(figsize=(5, 4))
    for s, u in f3["profiles"].items():
        ax.plot(u, f3["z"], label=f"s = {s}")
    ax.set_xlabel("|u| / max |u|")
    ax.set_ylabel("z = z̄ / h0")
    ax.set_title("Figure 3: velocity profile in the gap")
    ax.legend()
    save(fig, FIGURE_FILES[0],
         "Figure 3: amplitude of the velocity across the gap (z = 0 and 1 the walls), scaled "
         "to its maximum, for the shear wave numbers s of the paper's figure: nearly parabolic "
         "(viscous) at s = 0.5, a flat core between thin boundary layers (inertial) at "
         "s = 100.")

    sweeps = {"translating": results["figures_5_6"], "rotating": results["figures_8_9"]}
    for key, measured, fnum, label, table in (
        ("translating", TABLE_I, (5, 6), "translating panel", "Table I"),
        ("rotating", TABLE_II, (8, 9), "rotating panel", "Table II"),
    ):
        sw = {k: np.array(v, dtype=float) for k, v in sweeps[key].items()}  # None -> nan
        meas = np.array(measured)
        # |omega_e| / 2 pi and the phase resonance coincide to a fraction of a percent: one
        # curve, the phase resonance (what the experiments measured), with the bound in the
        # legend (two curves drawn on top of each other looked like one under two labels)
        df = _max_rel_diff(sw["f_eig_hz"], sw["f_phase_hz"])
        fig, ax = plt.subplots(figsize=(5.5, 4))
        ax.plot(sw["h0_mm"], sw["f_phase_hz"], "-",
                label=f"model, phase resonance\n(|complex eigenfrequency| within "
                      f"{100 * df:.2g} %)")
        ax.plot(sw["h0_mm"], sw["f_inviscid_hz"], "--", label="inviscid (B = 1, n = γ)")
        ax.plot(meas[:, 0], meas[:, 1], "s", color="C2", mfc="none",
                label=f"measured ({table})")
        ax.set_xlabel("h0 (mm)")
        ax.set_ylabel("f_n (Hz)")
        ax.set_title(f"Figure {fnum[0]}: eigenfrequency, {label}")
        ax.legend(fontsize="small")
        save(fig, f"fig{fnum[0]}_{key}_frequency.png",
             f"Figure {fnum[0]}: eigenfrequency of the {label} against the gap width. Solid: "
             "the model's phase resonance, the frequency the experiments measured; the "
             f"modulus of the complex eigenfrequency |ω_e|/2π lies within {100 * df:.2g} % "
             "of it over the whole range, so it is not drawn separately. Dashed: the "
             f"inviscid model (B = 1, n = γ). Squares: measured ({table}).")

        # likewise xi_phase = Im D / 2K at the phase resonance and xi_eig: one curve, xi_eig;
        # xi_phase only where the mode is overdamped (no complex root), where it passes 100 %
        dx = _max_rel_diff(sw["xi_phase_pct"], sw["xi_eig_pct"])
        over = ~np.isfinite(sw["xi_eig_pct"])
        fig, ax = plt.subplots(figsize=(5.5, 4))
        ax.semilogy(sw["h0_mm"], sw["xi_eig_pct"], "-",
                    label=f"model, complex eigenvalue\n(Im D/2K at phase resonance within "
                          f"{100 * dx:.2g} %)")
        caption = (f"Figure {fnum[1]}: damping ratio of the {label} against the gap width. "
                   "Solid: the model's ξ_eig = Im ω_e/|ω_e| from the complex eigenvalue; "
                   "ξ_phase = Im D/(2K) at the phase resonance lies within "
                   f"{100 * dx:.2g} % of it wherever both exist and is not drawn there. ")
        if over.any():
            h_over = float(sw["h0_mm"][over].max())
            ax.semilogy(sw["h0_mm"][over], sw["xi_phase_pct"][over], "x:", color="C3",
                        label="model overdamped, no complex root:\nIm D/2K at phase "
                              "resonance (> 100 %)")
            ax.axhline(100.0, color="0.5", lw=0.8, ls="-.", label="ξ = 100 % (critical)")
            caption += (f"For h0 up to {h_over:.3g} mm the model's mode is overdamped: it has "
                        "no complex eigenvalue and the solid curve ends. The crosses there are "
                        "ξ_phase, a measure of the loss at the phase resonance rather than the "
                        "damping ratio of a free vibration, which passes 100 % (up to "
                        f"{np.nanmax(sw['xi_phase_pct'][over]):.0f} %). ")
        ax.semilogy(meas[:, 0], meas[:, 2], "s", color="C2", mfc="none",
                    label=f"measured ({table})")
        ax.set_xlabel("h0 (mm)")
        ax.set_ylabel("ξ (%)")
        ax.set_title(f"Figure {fnum[1]}: damping, {label}")
        ax.legend(fontsize="small")
        save(fig, f"fig{fnum[1]}_{key}_damping.png", caption + f"Squares: measured ({table}).")

    fp = {k: np.array([r[k] for r in results["flexible_panel"]], dtype=float)
          for k in ("h0_mm", "f1_hz", "f1_inviscid_hz", "xi_pct", "shear_wave_number",
                    "f_vacuum_hz")}
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(fp["h0_mm"], fp["f1_hz"], "o-", label="viscothermal")
    ax.plot(fp["h0_mm"], fp["f1_inviscid_hz"], "s--", mfc="none", label="inviscid (B = 1, n = γ)")
    ax.axhline(fp["f_vacuum_hz"][0], color="0.5", lw=0.8, label="vacuum")
    ax.set_xlabel("h0 (mm)")
    ax.set_ylabel("f_1 (Hz)")
    ax.set_title("Figure 11: first eigenfrequency, flexible panel")
    ax.legend()
    save(fig, "fig11_flexible_frequency.png",
         "Figure 11: first eigenfrequency f1 = |ω1|/2π of the flexible panel (16 x 16 "
         "elements) against the gap width: viscothermal model (circles) and inviscid model "
         "(B = 1, n = γ; squares), with the vacuum frequency (line).")
    for key, log, ylabel, title, name, caption in (
        ("xi_pct", True, "ξ (%)", "Figure 12: damping of the first mode",
         "fig12_flexible_damping.png",
         "Figure 12: damping ratio ξ = Im ω1/|ω1| of the first coupled mode of the flexible "
         "panel against the gap width (the inviscid model has none)."),
        ("shear_wave_number", False, "s at the eigenfrequency",
         "Figure 13: shear wave number", "fig13_flexible_shear_wave_number.png",
         "Figure 13: shear wave number s = h0 √(ρ0 |ω1| / μ) at the first eigenfrequency of "
         "the flexible panel against the gap width: the lower s, the more viscosity and heat "
         "conduction matter."),
    ):
        fig, ax = plt.subplots(figsize=(5.5, 4))
        (ax.semilogy if log else ax.plot)(fp["h0_mm"], fp[key], "o-")
        ax.set_xlabel("h0 (mm)")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{title}, flexible panel")
        save(fig, name, caption)
    return written


def _fmt(x, digits: int = 4) -> str:
    if x is None:
        return "—"
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return str(x)


def _table_md(rows: list[dict], cols: list[tuple]) -> str:
    """A Markdown table; ``cols`` are (key, header) or (key, header, significant digits),
    4 digits by default; columns holding text are left-aligned."""
    head = "| " + " | ".join(c[1] for c in cols) + " |\n"
    text = [any(isinstance(r.get(c[0]), str) for r in rows) for c in cols]
    head += "|" + "|".join(":---" if t else "---:" for t in text) + "|\n"
    body = "".join("| " + " | ".join(_fmt(r.get(c[0]), *c[2:]) for c in cols) + " |\n"
                   for r in rows)
    return head + body


def _summary(results: dict) -> list[dict]:
    t1 = {r["h0_mm"]: r for r in results["table1"]}
    t2 = {r["h0_mm"]: r for r in results["table2"]}
    items = []

    def add(quantity, paper, ours, note=""):
        diff = None if paper is None or ours is None else 100 * (ours - paper) / paper
        items.append({"quantity": quantity, "paper": paper, "ours": ours,
                      "difference_pct": diff, "note": note})

    add("Table I added mass at 3 mm (kg)", QUOTED["translating_added_mass_3mm_kg"],
        t1[3.0]["added_mass_kg"], "from the phase-resonance shift")
    add("Table II added inertia at 3 mm (kg m^2)", QUOTED["rotating_added_inertia_3mm_kgm2"],
        t2[3.0]["added_inertia_kgm2"], "from the phase-resonance shift")
    for tname, t, meas in (("I", t1, TABLE_I), ("II", t2, TABLE_II)):
        for h0_mm, f, xi in (meas[0], meas[-1]):
            r = t[float(h0_mm)]
            add(f"Table {tname} f_n at {h0_mm} mm (Hz), measured", f, r["f_phase_hz"],
                "model: phase resonance")
            add(f"Table {tname} ξ at {h0_mm} mm (%), measured", xi, r["xi_eig_pct"],
                "model: complex eigenvalue")
    fp = {r["h0_mm"]: r for r in results.get("flexible_panel", [])}
    for h0_mm, quoted in sorted(QUOTED_ADDED_MASS_KG.items(), reverse=True):
        if float(h0_mm) in fp:
            add(f"Flexible panel generalized added mass at {h0_mm} mm (kg)", quoted,
                fp[float(h0_mm)]["added_mass_kg"], "unit mean-square mode, 16 x 16")
    for r in results.get("table3", []):
        add(f"Table III mode {r['mode']} (Hz), Blevins", r["blevins_hz"], r["exact_hz"],
            "ours: exact Levy solution")
        add(f"Table III mode {r['mode']} (Hz), B2000 16x16", r["b2000_hz"], r["fe_hz"],
            "ours: BFS 16 x 16")
    return items


def _span(values) -> tuple[float, float]:
    v = [x for x in values if x is not None]
    return min(v), max(v)


def _summary_note(results: dict) -> list[str]:
    """Which differences of the summary table are expected, and why (numbers from the run)."""
    t1, t2 = results["table1"], results["table2"]
    by1 = {r["h0_mm"]: r for r in t1}
    by2 = {r["h0_mm"]: r for r in t2}
    f1 = _span(r["f_phase_diff_pct"] for r in t1)
    x1 = _span(r["xi_eig_pct"] / r["xi_measured_pct"] for r in t1 if r["xi_eig_pct"])
    f2 = _span(r["f_phase_diff_pct"] for r in t2)
    x2 = _span(r["xi_eig_pct"] / r["xi_measured_pct"] for r in t2 if r["xi_eig_pct"])
    worst2 = max((r for r in t2 if r["xi_eig_pct"]),
                 key=lambda r: r["xi_eig_pct"] / r["xi_measured_pct"])
    e1, e2 = TRANSLATING_PANEL, ROTATING_PANEL
    w1 = 2 * np.pi * by1[3.0]["f_measured_hz"]
    w2 = 2 * np.pi * by2[3.0]["f_measured_hz"]
    ma_meas = e1.stiffness / w1**2 - e1.mass
    ia_meas = e2.stiffness / w2**2 - e2.inertia
    f_springs = np.sqrt(e2.stiffness_from_springs / e2.inertia) / (2 * np.pi)
    above = "above" if f1[0] > 0 else "from"
    t3 = results["table3"]
    d3 = _span(100 * (r["exact_hz"] / r[k] - 1) for r in t3 for k in ("blevins_hz", "b2000_hz"))
    fp = [r for r in results["flexible_panel"] if r.get("quoted_added_mass_kg")]
    dfp = max((abs(r["added_mass_kg"] / r["quoted_added_mass_kg"] - 1) for r in fp), default=0)
    lines = [
        "**Which differences are expected.** Tables I and II compare the model with the "
        "experiments (the paper's own model curves are lost with its figures), and the paper "
        "itself calls that agreement \"fair\":",
        "",
        f"* Table I (translating panel): the model's phase resonance lies {f1[0]:.1f} to "
        f"{f1[1]:.1f} % {above} the measured resonance and its damping is {x1[0]:.2f} to "
        f"{x1[1]:.2f} times the measured one, a known difference between this "
        "model and the experiment. The added mass follows the frequency: the paper's "
        f"\"20 kg\" at 3 mm is what the measured {by1[3.0]['f_measured_hz']:g} Hz gives "
        f"(K/ω² − m = {ma_meas:.1f} kg); the model's phase resonance, "
        f"{by1[3.0]['f_phase_hz']:.4g} Hz, gives {by1[3.0]['added_mass_kg']:.1f} kg.",
        f"* Table II (rotating panel): the stated springs (8 of 1959 N/m at 0.644 m, "
        f"I = 1.53 kg m²) would give a vacuum frequency of {f_springs:.1f} Hz, not the stated "
        f"{e2.f_vacuum_hz:g} Hz; the stated vacuum frequency is used (paper README, note 4). "
        f"The model's phase resonance is {f2[0]:+.1f} to {f2[1]:+.1f} % from the measured "
        f"one and its damping {x2[0]:.2f} to {x2[1]:.2f} times the measured, the largest "
        f"ratio at {worst2['h0_mm']:g} mm, where the model's damping is "
        f"{worst2['xi_eig_pct']:.0f} % (near critical). The quoted "
        f"5.5 kg m² at 3 mm is close to what the measured frequency gives ({ia_meas:.2f} "
        f"kg m²); the model gives {by2[3.0]['added_inertia_kgm2']:.2f} kg m².",
        "* Table III: Blevins's modes 1 and 3 are plate-strip (beam) approximations and "
        "B2000's four-noded shells are stiff; the exact (Levy) values differ from theirs by "
        f"{d3[0]:+.1f} to {d3[1]:+.1f} %.",
        "* The flexible panel's generalized added masses compare model with model (the "
        f"paper's finite element calculation): they agree within {100 * dfp:.1f} %.",
        "",
    ]
    return lines


def _flexible_md(results: dict) -> list[str]:
    rows = results["flexible_panel"]
    lines = ["## Flexible solar panel over a wall (section 4.4, figures 11-13)", "",
             "The panel of eq. (37) on the plate of Table III, open gap edges, 16 x 16 BFS plate "
             "and Q1 gap elements as in the paper. First coupled mode: f1 = |ω1|/2π, "
             "ξ = Im ω1/|ω1| (complex root of the coupled operator), s at 2π f1; generalized "
             "added mass m_a = m_gen (ω_vac²/|ω1|² − 1) with the mode scaled to unit "
             "mean-square displacement over the panel (m_gen = panel mass, 2.35 kg): this is "
             "the normalization the paper's 22 kg and 82 kg imply (a unit-maximum mode would "
             "give half). The paper's figures 11-13 survive only as captions, so only the "
             "added masses can be compared in numbers.", ""]
    lines.append(_table_md(rows, [
        ("h0_mm", "h0 (mm)"), ("f1_hz", "f1 (Hz)"), ("f1_inviscid_hz", "f1 inviscid (Hz)"),
        ("xi_pct", "ξ (%)"), ("shear_wave_number", "s"), ("added_mass_kg", "m_a (kg)"),
        ("added_mass_inviscid_kg", "m_a inviscid (kg)"),
        ("quoted_added_mass_kg", "paper m_a (kg)")]))
    visc_more = all(r["f1_hz"] < r["f1_inviscid_hz"] for r in rows)
    lines.append("As the paper observes, viscosity and heat conduction add a little mass: the "
                 "viscothermal f1 lies below the inviscid one at "
                 + ("every" if visc_more else "not every") + " gap width.")
    ref = results.get("flexible_refinement", [])
    if ref:
        lines += ["", "Mesh convergence (plate and gap n x n):", "",
                  _table_md(ref, [("h0_mm", "h0 (mm)"), ("n_elements", "n"),
                                  ("n_dofs", "unknowns"), ("f1_hz", "f1 (Hz)"),
                                  ("xi_pct", "ξ (%)"), ("added_mass_kg", "m_a (kg)")])]
    warn = [f"{r['h0_mm']:g} mm: {w}" for r in rows for w in r.get("validity_warnings", [])]
    if warn:
        lines += ["", "Outside the model's validity limits:", ""] + [f"* {w}" for w in warn]
    return lines + [""]


def _report(results: dict, figures: list[tuple[str, str]]) -> str:
    lines = ["# skfem-narrowgap: reproduction of *Air loads on solar panels during launch*", ""]
    lines.append(f"skfem-narrowgap {__version__}; run time {results['meta']['run_time_s']:.1f} s."
                 " SI units, time convention exp(iωt). Air of eq. (21) (p0 = ρ0 c0²/γ = "
                 f"{PAPER_AIR.mean_pressure:.0f} Pa). Tables show 4 significant digits "
                 "(differences in % 3); results.json holds the full precision.")
    lines += ["", "## Summary", ""]
    lines.append(_table_md(results["summary"], [("quantity", "quantity"), ("paper", "paper"),
                                                ("ours", "ours"),
                                                ("difference_pct", "difference (%)", 3),
                                                ("note", "note")]))
    lines += _summary_note(results)
    lines += ["## Definitions", "",
              "* **f_phase**: phase resonance (Re D(ω) = 0, response 90° behind the force), what "
              "the experiments measured. **ξ_phase** = Im D / (2K) there.",
              "* **f_eig** = |ω_e|/2π and **ξ_eig** = Im ω_e / |ω_e| from the complex root ω_e "
              "of D(ω) = K − ω²m − Z(ω) = 0 (the decaying free vibration exp(iω_e t)); "
              "**f_damped** = Re ω_e / 2π.",
              "* **f_amp**: amplitude resonance (peak of |1/D|), lower than f_phase when damped.",
              "* **added mass** = K/ω_p² − m = Re Z(ω_p)/ω_p², at the phase resonance.",
              "* **f_inviscid**: phase resonance with B = 1, n = γ (section 2.4), no damping.",
              "* **s**: shear wave number at the model's phase resonance.", ""]
    cols = [("h0_mm", "h0 (mm)"), ("f_measured_hz", "f meas (Hz)"), ("f_phase_hz", "f_phase"),
            ("f_phase_diff_pct", "Δf (%)", 3), ("f_eig_hz", "f_eig"),
            ("f_amplitude_hz", "f_amp"), ("f_inviscid_hz", "f_inviscid"),
            ("xi_measured_pct", "ξ meas (%)"), ("xi_eig_pct", "ξ_eig (%)"),
            ("xi_eig_diff_pct", "Δξ (%)", 3), ("xi_phase_pct", "ξ_phase (%)"),
            ("shear_wave_number", "s")]
    fe_cols = [("h0_mm", "h0 (mm)"), ("f_phase_hz", "f_phase series"),
               ("f_phase_fe_hz", "f_phase FE"), ("xi_eig_pct", "ξ_eig series (%)"),
               ("xi_eig_fe_pct", "ξ_eig FE (%)")]
    for key, title, mass_key, mass_label in (
        ("table1", "Table I: translating panel (section 3.1)", "added_mass_kg", "m_a (kg)"),
        ("table2", "Table II: rotating panel (section 3.2)", "added_inertia_kgm2",
         "I_a (kg m²)"),
    ):
        lines += [f"## {title}", ""]
        if key == "table2":
            lines += ["The vacuum frequency is the stated 2.96 Hz: the spring data of eq. (29) "
                      "(8 springs of 1959 N/m at 0.644 m, I = 1.53 kg m²) would give 10.4 Hz "
                      "(paper README point 4).", ""]
        lines.append(_table_md(results[key], cols + [(mass_key, mass_label)]))
        rows = results[key]
        worst_f = max(rows, key=lambda r: abs(r["f_phase_diff_pct"]))
        worst_x = max((r for r in rows if r["xi_eig_diff_pct"] is not None),
                      key=lambda r: abs(r["xi_eig_diff_pct"]))
        lines.append(
            f"Model and experiment disagree most in frequency at h0 = {worst_f['h0_mm']:g} mm "
            f"({worst_f['f_phase_diff_pct']:+.1f} %), in damping at h0 = "
            f"{worst_x['h0_mm']:g} mm ({worst_x['xi_eig_diff_pct']:+.0f} %).")
        over = [f"{r['h0_mm']:g} mm" for r in rows if r["xi_eig_pct"] is None]
        if over:
            lines.append(f"The model's mode is critically damped or overdamped at {', '.join(over)}"
                         ": no complex eigenfrequency (—); phase resonance is still defined.")
        lines += ["", f"The same with the finite element gap ({FE_GAP['n_elements']} x "
                  f"{FE_GAP['n_elements']} {FE_GAP['element']} elements, open edges) beside "
                  "the series:", "", _table_md(rows, fe_cols)]
        fe_dev = max(abs(r["f_phase_fe_hz"] / r["f_phase_hz"] - 1) for r in rows)
        lines.append(f"Largest relative difference FE vs series in f_phase: {fe_dev:.1e}.")
        warn = [f"{r['h0_mm']:g} mm: {w}" for r in rows for w in r["validity_warnings"]]
        if warn:
            lines += ["", "Outside the model's validity limits:", ""]
            lines += [f"* {w}" for w in warn]
        lines.append("")
    lines += ["## Table III: flexible panel in vacuum (section 4.4)", "",
              "Kirchhoff plate, simply supported short sides, free long sides; BFS elements. "
              "'exact' is the Levy solution (derived, `skfem_narrowgap.reference.levy`).", ""]
    lines.append(_table_md(results["table3"], [
        ("mode", "mode"), ("blevins_hz", "Blevins (Hz)"), ("b2000_hz", "B2000 (Hz)"),
        ("fe_hz", "ours 16x16"), ("fe_fine_hz", "ours 64x64"), ("exact_hz", "exact (Levy)")]))
    lines += ["Blevins's modes 1 and 3 are the plate-strip (beam) values (π/L)² √(D/ρt)/2π "
              "and 4 times it; the free long sides lower the exact values by 3.0 % and 1.8 %. "
              "B2000's four-noded shells are 0.3-2 % stiff; the 16 x 16 BFS mesh is within "
              "2e-5 of the exact values.", ""]
    lines += _flexible_md(results)
    if figures:
        lines += ["## Figures", ""]
        for name, caption in figures:
            lines += [f"![{name}]({name})", "", f"*{caption}*", ""]
    return "\n".join(lines)


def _flexible_rows(say: Callable[[str], None]) -> list[dict]:
    """The flexible-panel sweep with the validity warnings of each gap (at f1)."""
    rows = flexible_panel_sweep(progress=say)
    for r in rows:
        r["validity_warnings"] = check_validity(2 * np.pi * r["f1_hz"], r["h0_mm"] * 1e-3,
                                                FLEXIBLE_PANEL["ly"], PAPER_AIR, warn=False)
    return rows


def compute(n_sweep: int = 30, progress: bool | Callable[[str], None] | None = False) -> dict:
    """Every benchmark of :func:`run`, writing nothing.

    Parameters
    ----------
    n_sweep : int
        Number of gap widths in the model curves of figures 5, 6, 8, 9 (>= 2).
    progress : bool, None or callable(str)
        As for :func:`run`: one report per stage (all of :data:`STAGES` but the last,
        the writing) and messages inside the stages.

    Returns
    -------
    dict
        The content of ``results.json`` without ``meta["run_time_s"]`` and
        ``meta["figures"]``.
    """
    stages = progress if isinstance(progress, _Stages) else _Stages(progress, len(STAGES) - 1)
    n_sweep = _check_n_sweep(n_sweep)
    say = stages.say
    results: dict = {"meta": {"version": __version__, "units": "SI",
                              "time_convention": "exp(i omega t)"}}
    stages.start(0)
    results["table1"] = table1(progress=say)
    results["table2"] = table2(progress=say)
    stages.end(0)
    stages.start(1)
    for key, fn, kind in (("table1", table1, "translating"), ("table2", table2, "rotating")):
        with warnings.catch_warnings():  # the series rows list the same validity warnings
            warnings.simplefilter("ignore", ModelValidityWarning)
            fe_rows = fn(gap_load_factory=fe_gap_load_factory(kind, **FE_GAP),
                         progress=lambda m: say(f"{m}, finite element gap"))
        for row, fe in zip(results[key], fe_rows, strict=True):
            for k in FE_KEYS:
                row[f"{k.removesuffix('_hz').removesuffix('_pct')}_fe"
                    + ("_hz" if k.endswith("_hz") else "_pct")] = fe[k]
    stages.end(1)
    stages.start(2)
    results["table3"] = [{**r, "label": list(r["label"]),
                          "fe_hz_by_mesh": {str(n): f for n, f in r["fe_hz_by_mesh"].items()}}
                         for r in table3()]
    stages.end(2)
    stages.start(3)
    results["flexible_panel"] = _flexible_rows(say)
    stages.end(3)
    stages.start(4)
    # one mesh at a time (the same computation as all at once) to report each step
    results["flexible_refinement"] = []
    for i, n in enumerate(FLEXIBLE_REFINEMENT):
        rows = mesh_refinement((3, 10), (n,))
        results["flexible_refinement"] += rows
        say(f"mesh convergence: n = {n} done ({i + 1}/{len(FLEXIBLE_REFINEMENT)}), f1 = "
            + ", ".join(f"{r['f1_hz']:.5g} Hz at {r['h0_mm']:g} mm" for r in rows))
    stages.end(4)
    stages.start(5)
    results["figure3"] = figure3_data()
    sweeps = {}
    h0 = np.geomspace(2.5e-3, 60e-3, n_sweep)
    for kind in ("translating", "rotating"):
        say(f"model curves over gap width: {kind} panel ({n_sweep} gaps)")
        sweeps[kind] = gap_sweep(kind, h0)
    results["figures_5_6"] = sweeps["translating"]
    results["figures_8_9"] = sweeps["rotating"]
    results["summary"] = _summary(results)
    stages.end(5)
    return results


def _check_n_sweep(n_sweep) -> int:
    if isinstance(n_sweep, bool) or not isinstance(n_sweep, int | np.integer) or n_sweep < 2:
        raise ValueError(f"n_sweep must be an integer >= 2 (gap widths in the model curves), "
                         f"got {n_sweep!r}")
    return int(n_sweep)


# -- the output directory --------------------------------------------------------------------
def _target(out) -> Path:
    """``out`` as an absolute path; the empty string and a file are errors."""
    if isinstance(out, bytes):
        out = os.fsdecode(out)
    if not isinstance(out, str | os.PathLike):
        raise TypeError(f"out must be a str or path-like, got {type(out).__name__}")
    text = os.fspath(out)
    if not text.strip():
        raise ValueError(f"out must name a directory (for the current one: '.'), got {text!r}")
    p = Path(os.path.realpath(text))  # a symbolic link: its directory, and beside that
    if p.exists() and not p.is_dir():
        raise ValueError(f"out {text!r} is a file, not a directory")
    return p


def _read_manifest(d: Path) -> set[str] | None:
    """The files listed by the manifest in ``d``, or None if it has none (or a broken one)."""
    try:
        data = json.loads((d / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    if (not isinstance(data, dict) or not str(data.get("written_by", "")).startswith(_WRITER)
            or not isinstance(data.get("files"), list)):
        return None
    return {f for f in data["files"] if isinstance(f, str) and "/" not in f}


def _legacy_reproduction(d: Path, entries: set[str]) -> bool:
    """A reproduction written before the manifest existed: only its file names, and a
    results.json of ours."""
    if "results.json" not in entries or not entries <= set(DATA_FILES + FIGURE_FILES):
        return False
    try:
        meta = json.loads((d / "results.json").read_text()).get("meta", {})
    except (OSError, ValueError, AttributeError):
        return False
    return isinstance(meta, dict) and "version" in meta and "time_convention" in meta


def _previous(d: Path, overwrite: bool) -> set[str]:
    """Names of a previous reproduction's files in ``d`` (to be replaced as a whole).

    Raises :class:`OutputDirectoryError` if ``d`` holds anything else, unless ``overwrite``.
    """
    if not d.is_dir():
        return set()
    entries = {e.name for e in d.iterdir() if not e.name.startswith(_TMP_INSIDE)}
    listed = _read_manifest(d)
    if listed is None:
        listed = entries if _legacy_reproduction(d, entries) else set()
    foreign = entries - listed - {MANIFEST}
    if foreign and not overwrite:
        raise OutputDirectoryError(d, sorted(foreign))
    return listed & entries


def _make_tmp(target: Path) -> Path:
    """The temporary directory of a run: beside ``target`` (on the same filesystem, so that
    the final moves are renames); inside an existing ``target`` when beside it is another
    filesystem (``target`` a mount point) or cannot be written."""
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-", dir=target.parent))
    except OSError:
        if not target.is_dir():
            raise
        return Path(tempfile.mkdtemp(prefix=_TMP_INSIDE, dir=target))
    if target.is_dir() and tmp.stat().st_dev != target.stat().st_dev:
        tmp.rmdir()
        return Path(tempfile.mkdtemp(prefix=_TMP_INSIDE, dir=target))
    return tmp


def _manifest_text(files) -> str:
    return json.dumps({"written_by": f"{_WRITER} {__version__}",
                       "files": sorted(files)}, indent=1) + "\n"


@contextlib.contextmanager
def _sigint_held(say: Callable[[str], None]):
    """Hold Ctrl-C off (main thread only) while the outputs are moved into place: the moves
    take milliseconds, and an interrupt between two of them would mix two runs."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    old = signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old if old is not None else signal.SIG_DFL)
        if caught:
            say("Ctrl-C held off while the outputs were moved into place: they are complete")


def _install(tmp: Path, target: Path, names: list[str], overwrite: bool,
             say: Callable[[str], None]) -> None:
    """Move the outputs written in ``tmp`` into ``target``.

    A new target: ``tmp`` is renamed to it (one atomic step). An existing one: the manifest
    first becomes the union of the old and new file lists (so that an interrupted move still
    leaves a directory recognised as a reproduction), each file is moved with an atomic
    rename, the previous reproduction's files not written again are removed, and the new
    manifest comes last.
    """
    previous = _previous(target, overwrite)  # again: the directory may have changed
    if not target.exists():
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes it private
        os.rename(tmp, target)
        return
    with _sigint_held(say):
        union = tmp / (MANIFEST + ".union")
        union.write_text(_manifest_text(previous | set(names)))
        os.replace(union, target / MANIFEST)
        for name in names:
            os.replace(tmp / name, target / name)
        for name in sorted(previous - set(names) - {MANIFEST}):
            (target / name).unlink(missing_ok=True)
        os.replace(tmp / MANIFEST, target / MANIFEST)
    shutil.rmtree(tmp, ignore_errors=True)


def run(out: str | os.PathLike = "reproduction",
        progress: bool | Callable[[str], None] | None = True, n_sweep: int = 30, *,
        overwrite: bool = False) -> dict:
    """Run every benchmark and write ``results.json``, CSV files, PNG figures, ``report.md``.

    Nothing is lost or mixed: the outputs are written to a temporary directory beside ``out``
    (same filesystem) and moved into place only after the whole run has succeeded, with
    :data:`MANIFEST` listing them. A failure (an error, a full disk, Ctrl-C) removes the
    temporary directory and leaves ``out`` as it was. A previous reproduction's outputs in
    ``out`` (listed by its manifest) are replaced as a whole: files it wrote that this run
    does not write again are removed.

    Parameters
    ----------
    out : str or path-like
        Output directory: new (created, with its parents), empty, or holding a previous
        reproduction. Not the empty string (use ``"."`` for the current directory).
    progress : bool, None or callable(str)
        True: one report per stage (:data:`STAGES`) and messages inside the stages, as a tqdm
        bar on a terminal and plain lines on stderr otherwise
        (:class:`~skfem_narrowgap.solvers.progress.Progress`); False or None: silent; a
        callable: called with each message.
    n_sweep : int
        Number of gap widths in the model curves of figures 5, 6, 8, 9 (>= 2).
    overwrite : bool
        Write into ``out`` although it holds files that no reproduction wrote: those are
        kept, files of the output names replaced.

    Returns
    -------
    dict
        The content of ``results.json``.

    Raises
    ------
    OutputDirectoryError
        ``out`` holds files that no reproduction wrote and ``overwrite`` is False (raised
        before any computation).
    ValueError
        ``out`` is the empty string or a file, or ``n_sweep`` < 2.
    OSError
        The temporary directory beside ``out`` cannot be made or the files not moved.
    """
    _check_n_sweep(n_sweep)
    target = _target(out)
    _previous(target, overwrite)  # refuse before half a minute of work, not after
    stages = _Stages(progress, len(STAGES))
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = _make_tmp(target)
    try:
        t0 = time.perf_counter()
        results = compute(n_sweep, stages)
        stages.start(len(STAGES) - 1)
        figures = _figures(tmp, results, stages.say)
        results["meta"]["run_time_s"] = time.perf_counter() - t0
        results["meta"]["figures"] = [name for name, _ in figures]
        _write_csv(tmp / "table3.csv", results["table3"])
        _write_csv(tmp / "flexible_panel.csv", results["flexible_panel"])
        _write_csv(tmp / "table1.csv", results["table1"])
        _write_csv(tmp / "table2.csv", results["table2"])
        _write_json(tmp / "results.json", results)
        (tmp / "report.md").write_text(_report(results, figures))
        names = list(DATA_FILES) + results["meta"]["figures"]
        (tmp / MANIFEST).write_text(_manifest_text(names + [MANIFEST]))
        _install(tmp, target, names, overwrite, stages.say)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        stages.close()
        raise
    stages.end(len(STAGES) - 1)
    stages.say(f"wrote {target / 'report.md'}, results.json, table1-3.csv, flexible_panel.csv "
               f"and {len(figures)} figures (listed in {MANIFEST})")
    stages.close()
    return results


if __name__ == "__main__":  # pragma: no cover
    run(sys.argv[1] if len(sys.argv) > 1 else "reproduction")
