r"""The air layer during the launch ascent: the flexible panel as the ambient pressure falls.

The story. On the pad the stowed solar panels sit in air at 1 atm, a few millimetres from the
spacecraft wall. The fairing vents during the ascent, and the gaps are open at their edges:
the gas leaves a gap in the Reynolds diffusion time :math:`12 \mu l^2 / (p_0 h_0^2)` (below
0.1 s down to 100 Pa for these gaps, see :doc:`/theory`, "Validity range"), so the pressure
in the gaps follows the ambient pressure. That pressure falls from 101 kPa to about 26 kPa at
10 km, 1 kPa at 31 km and 100 Pa at 48 km (standard atmosphere) within two to three
minutes, while the launcher's acoustic, transonic and max-q loads come and go. What happens
to the first mode of the panel of section 4.4 (:mod:`skfem_narrowgap.paper.flexible_panel`:
1.675 m x 1.25 m, 2.35 kg, simply supported on the short sides) at gaps of 3 mm and 10 mm?

The mathematics. The gas is dry air at :math:`T_0` = 288.15 K and pressure :math:`p_0`
(:func:`~skfem_narrowgap.physics.gas.air`). Viscosity and conductivity of a dilute gas do not depend
on the pressure, the density does, :math:`\rho_0 = p_0 / R T_0`. So as :math:`p_0` falls

* the added mass, proportional to :math:`\rho_0` in the inertial regime, falls and the
  frequency rises towards the vacuum value;
* the shear wave number :math:`s = h_0 \sqrt{\rho_0 \omega / \mu}` falls like
  :math:`\sqrt{p_0}`: the flow turns viscous (Reynolds regime, :math:`s \lesssim 1`);
* the squeeze number :math:`\sigma_{sq} = 12 \mu \omega l^2 / (p_0 h_0^2)` grows like
  :math:`1/p_0`: when :math:`\sigma_{sq} \gg 1` the air cannot leave the gap within a period and
  is compressed instead, a gas spring of stiffness up to :math:`p_0 A / h_0` (isothermal,
  n = 1) that lifts the frequency *above* the vacuum value (a negative added mass);
* the Knudsen number :math:`\mathrm{Kn} = \ell / h_0 \propto 1/p_0` grows: beyond
  Kn = 0.01 the no-slip walls of the model are no longer right. The sweep is therefore run
  twice, without and with first-order wall slip (``rarefaction="slip"``: Maxwell's velocity
  slip and Smoluchowski's temperature jump in B(s) and n(s sigma), :doc:`/theory`, "Rarefied
  gas"; full accommodation), which holds up to Kn of about 0.1. Slip lowers the effective
  viscosity (by the factor 1 + 6 Kn in the Reynolds limit): where the air flows out of the
  gap (squeeze number below 1) that lowers the damping, where the air is trapped and
  compressed (the gas spring) it *raises* the damping, whose viscous part there goes like
  :math:`\mu_\mathrm{eff}^{-1}`.

Each point is the complex eigenvalue :math:`\omega_1` of the coupled plate and gap
(:func:`~skfem_narrowgap.paper.flexible_panel.first_mode`: the root whose plate motion is mostly
the first vacuum mode), with
:math:`f_1 = |\omega_1| / 2\pi`, :math:`\xi = \operatorname{Im}\omega_1 / |\omega_1|` and the
generalized added mass at unit mean-square displacement. The matrices are assembled once per
gap width; a pressure changes only the complex scalars
(:meth:`~skfem_narrowgap.coupled.panel.CoupledPanel.with_gap_parameters`).

What it shows. At 10 mm the panel moves smoothly from 10.2 Hz (22 kg of air) at 1 atm to its
vacuum frequency of 33.1 Hz, its damping ratio staying between 3.3 % and 4.3 %. At 3 mm the
story is dramatic: at 1 atm the mode is at 5.4 Hz with 24 % damping (84 kg of air); as the
air thins the damping ratio climbs to 89 % at 4.7 kPa and reaches 1 near 3.3 kPa. There this
branch of the mode becomes *overdamped*: its roots reach the imaginary axis and the panel
creeps back without vibrating (at 3.2 kPa no oscillatory root has the fundamental's shape:
:func:`~skfem_narrowgap.paper.flexible_panel.first_mode` raises
:class:`~skfem_narrowgap.coupled.modes_result.OverdampedModeError`, which the script
catches). Below, the gas spring takes over: the air can no longer leave the gap within a
period, and the fundamental shape vibrates on its stiffness, at 153 Hz at 2.2 kPa (22 %
damping; a negative added mass, i.e. a stiffening), far above the vacuum frequency, falling
back towards it, still 25 % above at 100 Pa. From 215 Pa downwards the 3 mm gap has Kn >
0.01, outside the model's no-slip range (dotted in the figure); the 10 mm gap stays inside it
down to 100 Pa (its limit is 64 Pa).

With slip (dashed in the figure) nothing changes on the pad (Kn = 2e-5: the frequencies
agree to 1e-4). High in the ascent the slip matters for the damping, not for the frequency:
at 100 Pa and 3 mm (Kn = 0.022) the first mode stays at 41.4 Hz (0.2 % lower) while its
damping ratio rises from 4.3 % to 4.6 % (+8 %; the Reynolds equation with Burgdorfer's
effective viscosity :math:`\mu / (1 + 6\,\mathrm{Kn})` gives the same ratio to 0.2 %); at
10 mm and 100 Pa (Kn = 0.006), where the air still flows out of the gap, the damping ratio
falls by 3 % instead.

A caution on "the first mode". A coupled mode is named here by its shape: the vacuum mode
with the largest share of its plate motion (``vacuum_share`` of
:class:`~skfem_narrowgap.coupled.modes_result.CoupledModes`). Under coupling this strong a branch
of roots can change shape along the way: the gas-spring mode below 1.2 kPa, followed back up in
pressure, is not the fundamental of the pad but turns into a mode of another vacuum shape.
Read the curves as "the root shaped like the first plate mode", and look at the mode shapes
when two branches come close.

Results (module level): ``pressures`` (Pa, falling), ``gaps_mm``, ``vacuum_hz`` (first
vacuum mode, Hz), ``systems`` (h0 in mm -> the coupled panel, at 1 atm, no slip), and
``results``: h0 in mm -> dict of arrays over the pressures: ``f1_hz``, ``xi`` (damping
ratio, not %), ``added_mass_kg``, ``shear_wave_number``, ``knudsen``, ``overdamped`` (bool;
the other entries NaN there) and ``validity`` (the messages of
:func:`~skfem_narrowgap.physics.parameters.check_validity`, one list per pressure).
``slip_results``: the same with ``rarefaction="slip"``, over ``slip_pressures`` (every other
pressure, from 1 atm to 100 Pa). ``knudsen_limit_pa``: the pressure at which Kn = 0.01, per
gap width.
"""

from pathlib import Path

import numpy as np

from skfem_narrowgap.coupled.modes_result import OverdampedModeError
from skfem_narrowgap.fe.plates.vacuum import vacuum_modes
from skfem_narrowgap.paper.flexible_panel import PANEL_BCS, first_mode, panel_system
from skfem_narrowgap.physics.gas import air
from skfem_narrowgap.physics.parameters import KNUDSEN_LIMIT, check_validity

gaps_mm = (3, 10)
pressures = np.geomspace(101325.0, 100.0, 19)  # Pa, from the pad to about 48 km
temperature = 288.15  # K
n_elements = 12  # plate and gap elements per side (the paper: 16; 12 is within 0.3 %)
half_width = 0.625  # m, the smaller half-length: distance from the centre to an open edge


def fundamental(system):
    """(omega_1 in rad/s, generalized added mass in kg), or None if the mode is overdamped."""
    try:
        row = first_mode(system)
    except OverdampedModeError:  # its roots lie on the imaginary axis: no vibration
        return None
    return row["omega"], row["added_mass_kg"]


systems = {h: panel_system(h * 1e-3, n_elements, gas=air(pressures[0], temperature))
           for h in gaps_mm}
vacuum_hz = float(vacuum_modes(systems[gaps_mm[0]].plates[0], PANEL_BCS, 1)[0][0])



def ascent(h, rarefaction=None, at=pressures):
    """The first mode at gap ``h`` (mm) over the pressures ``at`` (Pa): a dict of arrays
    (see above)."""
    h0 = h * 1e-3
    rows = {k: np.full(len(at), np.nan) for k in
            ("f1_hz", "xi", "added_mass_kg", "shear_wave_number", "knudsen")}
    rows["overdamped"] = np.zeros(len(at), dtype=bool)
    rows["validity"] = []
    for i, p in enumerate(at):
        gas = air(p, temperature)
        mode = fundamental(systems[h].with_gap_parameters(gas=gas, rarefaction=rarefaction))
        rows["knudsen"][i] = gas.mean_free_path() / h0
        if mode is None:
            rows["overdamped"][i] = True
            omega = 2 * np.pi * vacuum_hz  # for the validity check only
        else:
            omega, rows["added_mass_kg"][i] = abs(mode[0]), mode[1]
            rows["f1_hz"][i] = omega / (2 * np.pi)
            rows["xi"][i] = mode[0].imag / abs(mode[0])
            rows["shear_wave_number"][i] = h0 * np.sqrt(gas.density * omega / gas.viscosity)
        rows["validity"].append(check_validity(omega, h0, half_width, gas, warn=False,
                                               rarefaction=rarefaction))
    return rows


results = {h: ascent(h) for h in gaps_mm}
slip_pressures = pressures[::2]  # every other pressure, 1 atm to 100 Pa (half the run time)
slip_results = {h: ascent(h, "slip", slip_pressures) for h in gaps_mm}

# Kn = l / h0 with l proportional to 1 / p0: the pressure where Kn reaches the limit
knudsen_limit_pa = {h: float(pressures[0] * air(pressures[0], temperature).mean_free_path()
                             / (KNUDSEN_LIMIT * h * 1e-3)) for h in gaps_mm}


def _broken(p: np.ndarray, ys: list, gaps: np.ndarray) -> tuple:
    """``p`` and each of ``ys`` with a NaN between two neighbours that have a pressure of
    ``gaps`` between them (a line plot then breaks there instead of joining across)."""
    p_out, y_out = [p[0]], [[y[0]] for y in ys]
    for i in range(1, p.size):
        lo, hi = sorted((p[i - 1], p[i]))
        if np.any((gaps > lo) & (gaps < hi)):
            p_out.append(np.sqrt(lo * hi))
            for y in y_out:
                y.append(np.nan)
        p_out.append(p[i])
        for y, values in zip(y_out, ys, strict=True):
            y.append(values[i])
    return (np.array(p_out), *(np.array(y) for y in y_out))


def visualize(filename: str | Path = "launch_ascent.png") -> Path | None:
    """First-mode frequency and damping ratio against the falling pressure (PNG).

    Returns the path written, or None if matplotlib is not installed.
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure")
        return None
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.6), constrained_layout=True)
    for h, color in zip(gaps_mm, ("C3", "C0"), strict=True):
        r, rs = results[h], slip_results[h]
        a1.semilogx(pressures, r["f1_hz"], "o-", color=color, ms=4, label=f"h0 = {h} mm")
        a2.semilogx(pressures, 100 * r["xi"], "o-", color=color, ms=4, label=f"h0 = {h} mm")
        # the slip points are fewer: no line across the pressures where the mode is overdamped
        p_slip, f_slip, xi_slip = _broken(slip_pressures, [rs["f1_hz"], 100 * rs["xi"]],
                                          pressures[r["overdamped"]])
        a1.semilogx(p_slip, f_slip, "x--", color=color, ms=5, lw=1, label=f"h0 = {h} mm, slip")
        a2.semilogx(p_slip, xi_slip, "x--", color=color, ms=5, lw=1, label=f"h0 = {h} mm, slip")
        for ax in (a1, a2):
            ax.axvline(knudsen_limit_pa[h], color=color, ls=":", lw=1.2)
            if r["overdamped"].any():  # shade up to half a pressure step around the points
                p_od = pressures[r["overdamped"]]
                step = np.sqrt(pressures[0] / pressures[1])
                ax.axvspan(p_od.min() / step, p_od.max() * step, color=color, alpha=0.12)
    a1.axhline(vacuum_hz, color="k", ls="--", lw=0.8, label=f"vacuum {vacuum_hz:.2f} Hz")
    a2.axhline(100, color="k", ls="--", lw=0.8, label="critical damping")
    a1.set_ylabel("first mode f1 = |omega|/2 pi (Hz)")
    a2.set_ylabel("damping ratio xi = Im omega/|omega| (%)")
    a1.text(2.6e3, 60, "overdamped\n(3 mm)", ha="center", fontsize=9, color="C3")
    for ax in (a1, a2):
        ax.set_xlim(pressures[0] * 1.3, pressures[-1] / 1.3)  # pressure falls to the right
        ax.set_xlabel("ambient pressure p0 (Pa); dotted: Kn = 0.01")
        ax.legend(loc="upper left")
        ax.grid(True, which="both", lw=0.3)
    fig.suptitle("Flexible panel of section 4.4 during the ascent (air at 288 K); "
                 "dashed: first-order wall slip")
    path = Path(filename)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


if __name__ == "__main__":
    print(f"vacuum frequency of the first mode: {vacuum_hz:.3f} Hz")
    for h in gaps_mm:
        r, rs = results[h], slip_results[h]
        print(f"\nh0 = {h} mm (Kn = 0.01 at {knudsen_limit_pa[h]:.0f} Pa); no slip | slip")
        print(f"{'p0 (Pa)':>9} {'f1 (Hz)':>8} {'xi (%)':>7} {'m_a (kg)':>9} {'s':>6} "
              f"{'Kn':>8} | {'f1 (Hz)':>8} {'xi (%)':>7}")
        for i, p in enumerate(pressures):
            if r["overdamped"][i]:
                line = f"{'overdamped: no oscillatory eigenvalue':>41}"
            else:
                line = (f"{r['f1_hz'][i]:8.3f} {100 * r['xi'][i]:7.2f} "
                        f"{r['added_mass_kg'][i]:9.2f} {r['shear_wave_number'][i]:6.2f}")
            j = i // 2  # the slip sweep has every other pressure
            slip = ("" if i % 2 else "overdamped" if rs["overdamped"][j]
                    else f"{rs['f1_hz'][j]:8.3f} {100 * rs['xi'][j]:7.2f}")
            note = "  (outside no-slip validity)" if r["validity"][i] else ""
            print(f"{p:9.0f} {line} {r['knudsen'][i]:8.1e} | {slip:>16}{note}")
    print(f"\nfigure: {visualize()}")
