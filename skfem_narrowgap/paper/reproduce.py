"""``narrowgap reproduce``: every table and figure of the paper the code can compute, with the
paper's numbers beside ours, written to a directory as JSON, CSV, PNG and a Markdown report.
"""

from __future__ import annotations

import csv
import json
import sys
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
from .data import FLEXIBLE_PANEL, QUOTED, TABLE_I, TABLE_II
from .experiments import fe_gap_load_factory, gap_sweep, table1, table2
from .flexible_panel import QUOTED_ADDED_MASS_KG, flexible_panel_sweep, mesh_refinement
from .table3 import table3

__all__ = ["run"]

#: The finite element gap of Tables I and II: 16 x 16 biquadratic elements, open edges.
FE_GAP = {"n_elements": 16, "element": "Q2"}
#: Meshes (elements per side, plate and gap) of the flexible-panel convergence check.
FLEXIBLE_REFINEMENT = (16, 32)
#: Results of the finite element gap added to each row with the suffix ``_fe``.
FE_KEYS = ("f_phase_hz", "f_eig_hz", "xi_eig_pct")


class Progress:
    """Progress lines on stderr with the elapsed time."""

    def __init__(self, enabled: bool = True):
        self.enabled = enabled
        self.t0 = time.perf_counter()

    def __call__(self, message: str) -> None:
        if self.enabled:
            print(f"[{time.perf_counter() - self.t0:6.1f} s] {message}", file=sys.stderr,
                  flush=True)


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


def _figures(out: Path, results: dict, sweeps: dict, progress: Progress) -> list[str]:
    plt = _plt()
    if plt is None:
        progress("matplotlib is not installed: figures skipped "
                 "(pip install 'skfem-narrowgap[figures]')")
        return []
    written = []

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(out / name, dpi=120)
        plt.close(fig)
        written.append(name)

    f3 = results["figure3"]
    fig, ax = plt.subplots(figsize=(5, 4))
    for s, u in f3["profiles"].items():
        ax.plot(u, f3["z"], label=f"s = {s}")
    ax.set_xlabel("|u| / max |u|")
    ax.set_ylabel("z = z̄ / h0")
    ax.set_title("Figure 3: velocity profile in the gap")
    ax.legend()
    save(fig, "fig3_velocity_profiles.png")

    for key, measured, fnum, label in (
        ("translating", TABLE_I, (5, 6), "translating panel"),
        ("rotating", TABLE_II, (8, 9), "rotating panel"),
    ):
        sw = {k: np.array(v, dtype=float) for k, v in sweeps[key].items()}  # None -> nan
        meas = np.array(measured)
        fig, ax = plt.subplots(figsize=(5.5, 4))
        ax.plot(sw["h0_mm"], sw["f_phase_hz"], "-", label="model, phase resonance")
        ax.plot(sw["h0_mm"], sw["f_eig_hz"], ":", label="model, |complex eigenfrequency|")
        ax.plot(sw["h0_mm"], sw["f_inviscid_hz"], "--", label="inviscid (B = 1, n = γ)")
        ax.plot(meas[:, 0], meas[:, 1], "s", mfc="none", label="measured")
        ax.set_xlabel("h0 (mm)")
        ax.set_ylabel("f_n (Hz)")
        ax.set_title(f"Figure {fnum[0]}: eigenfrequency, {label}")
        ax.legend()
        save(fig, f"fig{fnum[0]}_{key}_frequency.png")
        fig, ax = plt.subplots(figsize=(5.5, 4))
        ax.semilogy(sw["h0_mm"], sw["xi_eig_pct"], "-", label="model, complex eigenvalue")
        ax.semilogy(sw["h0_mm"], sw["xi_phase_pct"], ":", label="model, at phase resonance")
        ax.semilogy(meas[:, 0], meas[:, 2], "s", mfc="none", label="measured")
        ax.set_xlabel("h0 (mm)")
        ax.set_ylabel("ξ (%)")
        ax.set_title(f"Figure {fnum[1]}: damping, {label}")
        ax.legend()
        save(fig, f"fig{fnum[1]}_{key}_damping.png")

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
    save(fig, "fig11_flexible_frequency.png")
    for key, log, ylabel, title, name in (
        ("xi_pct", True, "ξ (%)", "Figure 12: damping of the first mode",
         "fig12_flexible_damping.png"),
        ("shear_wave_number", False, "s at the eigenfrequency",
         "Figure 13: shear wave number", "fig13_flexible_shear_wave_number.png"),
    ):
        fig, ax = plt.subplots(figsize=(5.5, 4))
        (ax.semilogy if log else ax.plot)(fp["h0_mm"], fp[key], "o-")
        ax.set_xlabel("h0 (mm)")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{title}, flexible panel")
        save(fig, name)
    return written


def _fmt(x, digits=5):
    if x is None:
        return "—"
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return str(x)


def _table_md(rows: list[dict], cols: list[tuple[str, str]]) -> str:
    head = "| " + " | ".join(c[1] for c in cols) + " |\n"
    head += "|" + "|".join("---:" for _ in cols) + "|\n"
    body = "".join("| " + " | ".join(_fmt(r.get(c[0])) for c in cols) + " |\n" for r in rows)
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


def _report(results: dict, figures: list[str]) -> str:
    lines = ["# skfem-narrowgap: reproduction of *Air loads on solar panels during launch*", ""]
    lines.append(f"skfem-narrowgap {__version__}; run time {results['meta']['run_time_s']:.1f} s."
                 " SI units, time convention exp(iωt). Air of eq. (21) (p0 = ρ0 c0²/γ = "
                 f"{PAPER_AIR.mean_pressure:.0f} Pa).")
    lines += ["", "## Summary", ""]
    lines.append(_table_md(results["summary"], [("quantity", "quantity"), ("paper", "paper"),
                                                ("ours", "ours"),
                                                ("difference_pct", "difference (%)"),
                                                ("note", "note")]))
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
            ("f_phase_diff_pct", "Δf (%)"), ("f_eig_hz", "f_eig"), ("f_amplitude_hz", "f_amp"),
            ("f_inviscid_hz", "f_inviscid"), ("xi_measured_pct", "ξ meas (%)"),
            ("xi_eig_pct", "ξ_eig (%)"), ("xi_eig_diff_pct", "Δξ (%)"),
            ("xi_phase_pct", "ξ_phase (%)"), ("shear_wave_number", "s")]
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
        lines += ["## Figures", ""] + [f"![{f}]({f})" for f in figures] + [""]
    return "\n".join(lines)


def _flexible_rows(say: Callable[[str], None]) -> list[dict]:
    """The flexible-panel sweep with the validity warnings of each gap (at f1)."""
    rows = flexible_panel_sweep(progress=say)
    for r in rows:
        r["validity_warnings"] = check_validity(2 * np.pi * r["f1_hz"], r["h0_mm"] * 1e-3,
                                                FLEXIBLE_PANEL["ly"], PAPER_AIR, warn=False)
    return rows


def run(out: str | Path = "reproduction", progress: bool | Callable[[str], None] = True,
        n_sweep: int = 30) -> dict:
    """Run every benchmark and write ``results.json``, CSV files, PNG figures, ``report.md``.

    Parameters
    ----------
    out : str or Path
        Output directory (created if needed).
    progress : bool or callable
        Print progress lines to stderr (or pass a callable taking a message).
    n_sweep : int
        Number of gap widths in the model curves of figures 5, 6, 8, 9.

    Returns
    -------
    dict
        The content of ``results.json``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    say = progress if callable(progress) else Progress(bool(progress))
    t0 = time.perf_counter()
    results: dict = {"meta": {"version": __version__, "units": "SI",
                              "time_convention": "exp(i omega t)"}}
    results["table1"] = table1(progress=say)
    results["table2"] = table2(progress=say)
    for key, fn, kind in (("table1", table1, "translating"), ("table2", table2, "rotating")):
        with warnings.catch_warnings():  # the series rows list the same validity warnings
            warnings.simplefilter("ignore", ModelValidityWarning)
            fe_rows = fn(gap_load_factory=fe_gap_load_factory(kind, **FE_GAP),
                         progress=lambda m: say(f"{m}, finite element gap"))
        for row, fe in zip(results[key], fe_rows, strict=True):
            for k in FE_KEYS:
                row[f"{k.removesuffix('_hz').removesuffix('_pct')}_fe"
                    + ("_hz" if k.endswith("_hz") else "_pct")] = fe[k]
    say("Table III: vacuum modes of the flexible panel (16, 32, 64 elements and Levy exact)")
    results["table3"] = [{**r, "label": list(r["label"]),
                          "fe_hz_by_mesh": {str(n): f for n, f in r["fe_hz_by_mesh"].items()}}
                         for r in table3()]
    say("flexible panel (section 4.4): first coupled mode against gap width, 16 x 16")
    results["flexible_panel"] = _flexible_rows(say)
    say(f"flexible panel: mesh convergence at 3 and 10 mm, n = {FLEXIBLE_REFINEMENT}")
    results["flexible_refinement"] = mesh_refinement((3, 10), FLEXIBLE_REFINEMENT)
    say("figure 3: velocity profiles")
    results["figure3"] = figure3_data()
    sweeps = {}
    h0 = np.geomspace(2.5e-3, 60e-3, n_sweep)
    for kind in ("translating", "rotating"):
        say(f"model curves over gap width: {kind} panel ({n_sweep} gaps)")
        sweeps[kind] = gap_sweep(kind, h0)
    results["figures_5_6"] = sweeps["translating"]
    results["figures_8_9"] = sweeps["rotating"]
    results["summary"] = _summary(results)
    say("figures")
    figures = _figures(out, results, sweeps, say)
    results["meta"]["run_time_s"] = time.perf_counter() - t0
    results["meta"]["figures"] = figures
    _write_csv(out / "table3.csv", results["table3"])
    _write_csv(out / "flexible_panel.csv", results["flexible_panel"])
    _write_csv(out / "table1.csv", results["table1"])
    _write_csv(out / "table2.csv", results["table2"])
    with (out / "results.json").open("w") as f:
        json.dump(results, f, indent=1, default=_json_default, allow_nan=False)
    (out / "report.md").write_text(_report(results, figures))
    say(f"wrote {out / 'report.md'}, results.json, table1-3.csv, flexible_panel.csv and "
        f"{len(figures)} figures")
    return results


if __name__ == "__main__":  # pragma: no cover
    run(sys.argv[1] if len(sys.argv) > 1 else "reproduction")
