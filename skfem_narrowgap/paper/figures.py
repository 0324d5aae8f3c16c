"""The figures of ``narrowgap reproduce`` (PNG, with matplotlib, the ``figures`` extra): figure 3,
the model curves with the measurements of figures 5, 6, 8, 9, and the flexible panel of
figures 11-13, each with the caption the report prints under it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from .data import TABLE_I, TABLE_II

__all__ = ["FIGURE_FILES", "SWEEP_KEYS", "pyplot", "render_sweep_figures",
           "render_table_figures", "write_figures"]

#: The figures, in the order of the report.
FIGURE_FILES = ("fig3_velocity_profiles.png", "fig5_translating_frequency.png",
                "fig6_translating_damping.png", "fig8_rotating_frequency.png",
                "fig9_rotating_damping.png", "fig11_flexible_frequency.png",
                "fig12_flexible_damping.png", "fig13_flexible_shear_wave_number.png",
                "fig_outer_air.png", "fig_validation_translating.png",
                "fig_validation_rotating.png")

#: The results the figures of the sweeps are drawn from (figure 3, the model curves of figures
#: 5, 6, 8, 9, the flexible panel of figures 11-13): :func:`render_sweep_figures` needs only
#: these, the other figures (the outer air, the validation) the tables' results.
SWEEP_KEYS = ("figure3", "figures_5_6", "figures_8_9", "flexible_panel")

#: The rigid panels: (key, measured table, figure numbers, label, table name).
_RIGID = (
    ("translating", TABLE_I, (5, 6), "translating panel", "Table I"),
    ("rotating", TABLE_II, (8, 9), "rotating panel", "Table II"),
)

#: Figures 12 and 13: (key, log scale, y label, title, file name, caption).
_FLEXIBLE_CURVES = (
    ("xi_pct", True, "ξ (%)", "Figure 12: damping of the first mode",
     "fig12_flexible_damping.png",
     "Figure 12: damping ratio ξ = Im ω1/|ω1| of the first coupled mode of the flexible "
     "panel against the gap width (the inviscid model has none)."),
    ("shear_wave_number", False, "s at the eigenfrequency",
     "Figure 13: shear wave number", "fig13_flexible_shear_wave_number.png",
     "Figure 13: shear wave number s = h0 √(ρ0 |ω1| / μ) at the first eigenfrequency of "
     "the flexible panel against the gap width: the lower s, the more viscosity and heat "
     "conduction matter."),
)

#: A drawn figure: (matplotlib figure, file name, caption).
_Drawn = tuple[object, str, str]


def pyplot():
    """:mod:`matplotlib.pyplot` on the Agg backend, or None if matplotlib is not installed."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    return plt


def write_figures(out: Path, results: dict, say: Callable[[str], None],
                  rendered: dict[str, tuple[bytes, str]] | None = None
                  ) -> list[tuple[str, str]]:
    """Write the PNG figures into ``out``; return (file name, caption) pairs in the order of
    the report.

    ``rendered``: figures already drawn (:func:`render_sweep_figures` and
    :func:`render_table_figures`, on the worker process or here while it ran), written as
    they are; the others (all, for empty or None) are drawn here.
    """
    rendered = rendered or {}
    written = []
    for name, (png, caption) in rendered.items():
        (out / name).write_bytes(png)
        written.append((name, caption))
    groups = [g for g in (_sweep_figures, _table_figures)
              if not (rendered and _names(g, results) <= set(rendered))]
    if groups:
        plt = pyplot()
        if plt is None:
            say("matplotlib is not installed: figures skipped "
                "(pip install 'skfem-narrowgap[figures]')")
            return written
        for group in groups:
            for fig, name, caption in group(plt, results):
                _save(plt, fig, out / name)
                written.append((name, caption))
    return sorted(written, key=lambda item: FIGURE_FILES.index(item[0]))


def _names(group, results: dict) -> set[str]:
    """The file names of the figures ``group`` draws from ``results``."""
    if group is _sweep_figures:
        return set(FIGURE_FILES[:8])
    return ({FIGURE_FILES[8]} if "outer_air" in results else set()) | (
        set(FIGURE_FILES[9:]) if "validation" in results else set())


def render_sweep_figures(sweeps: dict) -> dict[str, tuple[bytes, str]]:
    """The figures of the sweeps (:data:`SWEEP_KEYS` of the results) as PNG files in memory,
    ``{file name: (PNG bytes, caption)}`` in the order of the report, the same bytes as
    :func:`write_figures` writes; empty without matplotlib."""
    return _rendered(_sweep_figures, sweeps)


def render_table_figures(results: dict) -> dict[str, tuple[bytes, str]]:
    """The figures of the tables' results (the outer air, the validation; those of them
    ``results`` holds, with ``table1`` and ``table2`` for the validation's) as PNG files in
    memory, as :func:`render_sweep_figures` does for the sweeps; empty without matplotlib."""
    return _rendered(_table_figures, results)


def _rendered(group, results: dict) -> dict[str, tuple[bytes, str]]:
    """``{file name: (PNG bytes, caption)}`` of the figures ``group`` draws."""
    import io

    plt = pyplot()
    if plt is None:
        return {}
    out = {}
    for fig, name, caption in group(plt, results):
        buffer = io.BytesIO()
        _save(plt, fig, buffer)
        out[name] = (buffer.getvalue(), caption)
    return out


def _save(plt, fig, target) -> None:
    """Lay ``fig`` out, save it as PNG (a path or a file object) and close it."""
    if fig.get_layout_engine() is None:  # a figure may bring its own (constrained)
        fig.tight_layout()
    fig.savefig(target, dpi=120, format="png")
    plt.close(fig)


def _drawn(plt, results: dict) -> Iterator[_Drawn]:
    """The figures in the order of the report, each drawn after the previous one is saved."""
    yield from _sweep_figures(plt, results)
    yield from _table_figures(plt, results)


def _sweep_figures(plt, results: dict) -> Iterator[_Drawn]:
    """The figures drawn from :data:`SWEEP_KEYS` alone, in the order of the report."""
    yield _figure3(plt, results["figure3"])
    sweeps = {"translating": results["figures_5_6"], "rotating": results["figures_8_9"]}
    for key, measured, fnum, label, table in _RIGID:
        sw = {k: np.array(v, dtype=float) for k, v in sweeps[key].items()}  # None -> nan
        meas = np.array(measured)
        yield _rigid_frequency(plt, sw, meas, key, fnum[0], label, table)
        yield _rigid_damping(plt, sw, meas, key, fnum[1], label, table)
    fp = {k: np.array([r[k] for r in results["flexible_panel"]], dtype=float)
          for k in ("h0_mm", "f1_hz", "f1_inviscid_hz", "xi_pct", "shear_wave_number",
                    "f_vacuum_hz")}
    yield _flexible_frequency(plt, fp)
    for curve in _FLEXIBLE_CURVES:
        yield _flexible_curve(plt, fp, *curve)


def _table_figures(plt, results: dict) -> Iterator[_Drawn]:
    """The figures of the outer air and the validation (where the results hold them)."""
    if "outer_air" in results:
        yield _outer_air(plt, results["outer_air"])
    if "validation" in results:
        for key, _, _, label, table in _RIGID:
            yield _validation(plt, results["validation"], results, key, label, table)


def _max_rel_diff(a, b) -> float:
    """Largest |a/b - 1| where both are defined (NaN entries skipped)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ok = np.isfinite(a) & np.isfinite(b)
    return float(np.max(np.abs(a[ok] / b[ok] - 1))) if ok.any() else 0.0


def _figure3(plt, f3: dict) -> _Drawn:
    """Figure 3: the velocity profiles across the gap."""
    fig, ax = plt.subplots(figsize=(5, 4))
    for s, u in f3["profiles"].items():
        ax.plot(u, f3["z"], label=f"s = {s}")
    ax.set_xlabel("|u| / max |u|")
    ax.set_ylabel("z = z̄ / h0")
    ax.set_title("Figure 3: velocity profile in the gap")
    ax.legend()
    return (fig, FIGURE_FILES[0],
            "Figure 3: amplitude of the velocity across the gap (z = 0 and 1 the walls), scaled "
            "to its maximum, for the shear wave numbers s of the paper's figure: nearly "
            "parabolic (viscous) at s = 0.5, a flat core between thin boundary layers "
            "(inertial) at s = 100.")


def _rigid_frequency(plt, sw: dict, meas: np.ndarray, key: str, fnum: int, label: str,
                     table: str) -> _Drawn:
    """Figure 5 or 8: the eigenfrequency of a rigid panel against the gap width."""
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
    ax.set_title(f"Figure {fnum}: eigenfrequency, {label}")
    ax.legend(fontsize="small")
    return (fig, f"fig{fnum}_{key}_frequency.png",
            f"Figure {fnum}: eigenfrequency of the {label} against the gap width. Solid: "
            "the model's phase resonance, the frequency the experiments measured; the "
            f"modulus of the complex eigenfrequency |ω_e|/2π lies within {100 * df:.2g} % "
            "of it over the whole range, so it is not drawn separately. Dashed: the "
            f"inviscid model (B = 1, n = γ). Squares: measured ({table}).")


def _rigid_damping(plt, sw: dict, meas: np.ndarray, key: str, fnum: int, label: str,
                   table: str) -> _Drawn:
    """Figure 6 or 9: the damping ratio of a rigid panel against the gap width."""
    # likewise xi_phase = Im D / 2K at the phase resonance and xi_eig: one curve, xi_eig;
    # xi_phase only where the mode is overdamped (no complex root), where it passes 100 %
    dx = _max_rel_diff(sw["xi_phase_pct"], sw["xi_eig_pct"])
    over = ~np.isfinite(sw["xi_eig_pct"])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.semilogy(sw["h0_mm"], sw["xi_eig_pct"], "-",
                label=f"model, complex eigenvalue\n(Im D/2K at phase resonance within "
                      f"{100 * dx:.2g} %)")
    caption = (f"Figure {fnum}: damping ratio of the {label} against the gap width. "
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
    ax.set_title(f"Figure {fnum}: damping, {label}")
    ax.legend(fontsize="small")
    return fig, f"fig{fnum}_{key}_damping.png", caption + f"Squares: measured ({table})."


def _flexible_frequency(plt, fp: dict) -> _Drawn:
    """Figure 11: the first eigenfrequency of the flexible panel against the gap width."""
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(fp["h0_mm"], fp["f1_hz"], "o-", label="viscothermal")
    ax.plot(fp["h0_mm"], fp["f1_inviscid_hz"], "s--", mfc="none", label="inviscid (B = 1, n = γ)")
    # the vacuum frequency (33 Hz) lies far above the curves (5-20 Hz): named, not drawn
    f_vac = fp["f_vacuum_hz"][0]
    ax.plot([], [], " ", label=f"vacuum: {f_vac:.4g} Hz (above the axis)")
    ax.set_xlabel("h0 (mm)")
    ax.set_ylabel("f_1 (Hz)")
    ax.set_title("Figure 11: first eigenfrequency, flexible panel")
    ax.legend()
    return (fig, "fig11_flexible_frequency.png",
            "Figure 11: first eigenfrequency f1 = |ω1|/2π of the flexible panel (16 x 16 "
            "elements) against the gap width: viscothermal model (circles) and inviscid model "
            f"(B = 1, n = γ; squares). The vacuum frequency, {f_vac:.4g} Hz, lies above the "
            "axis and is named in the legend only.")


def _flexible_curve(plt, fp: dict, key: str, log: bool, ylabel: str, title: str, name: str,
                    caption: str) -> _Drawn:
    """Figure 12 or 13: one quantity of the flexible panel's first mode against the gap."""
    fig, ax = plt.subplots(figsize=(5.5, 4))
    (ax.semilogy if log else ax.plot)(fp["h0_mm"], fp[key], "o-")
    ax.set_xlabel("h0 (mm)")
    ax.set_ylabel(ylabel)
    ax.set_title(f"{title}, flexible panel")
    return fig, name, caption


def _gap_axis(plt, ax) -> None:
    """The gap width on a log axis from 3 to 50 mm, labelled in mm at round values only."""
    ax.set_xscale("log")
    ax.set_xticks([3, 5, 10, 20, 50], ["3", "5", "10", "20", "50"])
    ax.xaxis.set_minor_formatter(plt.NullFormatter())
    ax.set_xlabel("h0 (mm)")


#: The six models of the outer-air figure: (key, label, colour, marker, line style).
_OUTER_MODELS = (("paper", "paper's model", "C0", "o", "-"),
                 ("radiation", "+ outer face, baffled", "C1", "v", "--"),
                 ("radiation_unbaffled", "+ outer face, unbaffled", "C2", "<", "--"),
                 ("end_correction", "+ end correction", "C3", "^", "-."),
                 ("both", "baffled face + end correction", "C4", "s", "-"),
                 ("both_unbaffled", "unbaffled face + end correction", "C5", "D", ":"))


def _outer_air(plt, study: dict) -> _Drawn:
    """Tables I and II six ways: the frequency's and the damping's difference from the
    measured against the gap width (differences, so that the six curves come apart)."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 8.5), layout="constrained")
    for row, (key, label) in enumerate((("table1", "translating panel (Table I)"),
                                        ("table2", "rotating panel (Table II)"))):
        rows = study[key]
        h0 = np.array([r["h0_mm"] for r in rows])
        xi_meas = np.array([r["xi_measured_pct"] for r in rows])
        for col in (0, 1):
            ax = axes[row, col]
            for m, name, colour, marker, style in _OUTER_MODELS:
                if col == 0:
                    y = np.array([r[f"f_{m}_diff_pct"] for r in rows], dtype=float)
                else:
                    y = np.array([r[f"xi_{m}_pct"] for r in rows], dtype=float) / xi_meas
                ax.plot(h0, y, marker=marker, ls=style, color=colour, ms=5, mfc="none",
                        label=name)
            ax.axhline(0.0 if col == 0 else 1.0, color="k", lw=0.8)
            _gap_axis(plt, ax)
            ax.set_ylabel("f_model / f_measured − 1 (%)" if col == 0
                          else "ξ_model / ξ_measured")
            ax.set_title(f"{'frequency' if col == 0 else 'damping'}, {label}",
                         fontsize="medium")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize="small")
    return (fig, "fig_outer_air.png",
            "Tables I and II with the air outside the gap (not the paper's model), drawn as "
            "differences from the measurements so that the six models come apart: the "
            "phase resonance's relative difference (left, %; 0 = measured) and the damping "
            "ratio of the complex eigenvalue over the measured one (right; 1 = measured) of "
            "the translating (top) and rotating (bottom) panels at the measured gap widths "
            "(log scale): the paper's model; plus the air on the outer face, baffled "
            "(Rayleigh integral) or unbaffled (half the free plate's added mass and "
            "radiation); plus Veijola's end correction at the open edges (finite element "
            "gap); and each face with the end correction. Points are missing where the mode "
            "is overdamped.")


#: The validation's models: (key, label, colour, marker).
_VALIDATION_MODELS = (("paper", "paper's model", "C0", "o"),
                      ("both", "+ baffled face + end corr.", "C4", "s"),
                      ("both_unbaffled", "+ unbaffled face + end corr.", "C5", "D"))


def _validation(plt, val: dict, results: dict, key: str, label: str,
                table: str) -> _Drawn:
    """One rig's validation: the residuals of the predictions from the widest gap's
    calibration, the vacuum frequency each gap implies, and the one-parameter fits."""
    rig = val[key]
    rows = rig["rows"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    nominal = results["table1" if key == "translating" else "table2"]
    h_nom = np.array([r["h0_mm"] for r in nominal])
    ax_f, ax_x, ax_v, ax_fit = axes.ravel()
    ax_f.plot(h_nom, [r["f_phase_diff_pct"] for r in nominal], "x:", color="0.4",
              label="paper's model, stated suspension")
    ax_x.plot(h_nom, [r["xi_eig_pct"] / r["xi_measured_pct"] if r["xi_eig_pct"] else np.nan
                      for r in nominal], "x:", color="0.4",
              label="paper's model, stated suspension")
    for m, name, colour, marker in _VALIDATION_MODELS:
        mr = [r for r in rows if r["model"] == m]
        h0 = np.array([r["h0_mm"] for r in mr])
        f_res = np.array([r["f_residual_pct"] for r in mr])
        band = np.abs([r["f_dh0_pct"] for r in mr]) * (1 + f_res / 100)
        ax_f.errorbar(h0, f_res, yerr=band, marker=marker, color=colour, mfc="none",
                      capsize=3, label=f"{name}, calibrated")
        xi = np.array([np.nan if r["xi_pct"] is None else r["xi_pct"] / r["xi_measured_pct"]
                       for r in mr])
        xi_band = np.abs([0.0 if r["xi_dh0_pct"] is None else r["xi_dh0_pct"] / 100
                          for r in mr]) * xi
        ax_x.errorbar(h0, xi, yerr=xi_band, marker=marker, color=colour, mfc="none",
                      capsize=3, label=f"{name}, calibrated")
        ax_v.plot(h0, [r["f_vacuum_alone_hz"] for r in mr], marker=marker, color=colour,
                  mfc="none", label=name)
        for p, style in (("stiffness", "-"), ("mass", "--")):
            ax_fit.plot(h0, [r[f"f_fit_{p}_residual_pct"] for r in mr], marker=marker,
                        ls=style, color=colour, mfc="none", ms=4,
                        label=f"{name}, {p} only")
    cal = rig["calibration_h0_mm"]
    ax_v.axhline(rig["f_vacuum_stated_hz"], color="k", lw=0.8, ls="--",
                 label=f"stated vacuum frequency {rig['f_vacuum_stated_hz']:g} Hz")
    for ax in (ax_f, ax_fit):
        ax.axhline(0.0, color="k", lw=0.8)
    ax_x.axhline(1.0, color="k", lw=0.8)
    titles = ("frequency: predicted / measured − 1 (%)", "damping: predicted / measured",
              "vacuum frequency each gap alone implies (Hz)",
              "least squares over all gaps: f / measured − 1 (%)")
    for ax, title in zip(axes.ravel(), titles, strict=True):
        _gap_axis(plt, ax)
        ax.set_title(title, fontsize="medium")
        ax.legend(fontsize="x-small")
    ax_f.axvline(cal, color="0.7", lw=4, alpha=0.5, zorder=0)
    ax_x.axvline(cal, color="0.7", lw=4, alpha=0.5, zorder=0)
    fig.suptitle(f"Validation, {label} ({table}): suspension from the {cal:g} mm gap alone")
    dh = val["dh0_mm"]
    return (fig, f"fig_validation_{key}.png",
            f"Validation of the {label} ({table}; data in validation_{key}.csv). Top: the "
            f"suspension's stiffness identified from the measured frequency at {cal:g} mm "
            "alone (grey band; the mass as stated), every other gap predicted with nothing "
            "fitted: the frequency's relative residual (left) and the damping over the "
            "measured (right), for the paper's gap model and with the outer air (baffled or "
            "unbaffled face) and the end correction; the bars are the change for a gap "
            f"±{dh:g} mm off; crosses: the paper's model with the stated suspension. Bottom "
            "left: the vacuum frequency sqrt(K/m)/2π of the stiffness each gap's measurement "
            "alone gives (flat if one stiffness explains every gap). Bottom right: the "
            "one-parameter least-squares fits over all gaps, stiffness only (solid) or mass "
            "only (dashed).")
