r"""A MEMS squeeze-film damper: a micrometre gap at kilohertz, against the Reynolds limit.

The story. A square proof mass, 500 um x 500 um, moves normal to the substrate 10 um below
it, as in an accelerometer or a vibrating gyroscope. The air film between them damps the
motion (squeeze-film damping) and, at high frequency, stiffens it (the trapped air cannot
escape in time: a gas spring). MEMS designers use the linearized Reynolds equation for this.
The narrow gap model contains it as the limit of a small shear wave number (section 2.3):

.. math::  B(s) \to \frac{i s^2}{12}, \qquad n \to 1, \qquad
           \nabla^2 P - \frac{12 i \mu \omega}{h_0^2 p_0} P
           = \frac{12 i \mu \omega}{h_0^3} W,

so the full viscothermal model must approach the Reynolds result for s -> 0 and part from it
as inertia (s ~ 1) and heat conduction (n between 1 and gamma) enter. At low frequency the
film is incompressible and the damping coefficient is the classical
:math:`c = 12 \mu/h_0^3 \int \phi\,dA = 0.42173\,\mu L^4 / h_0^3` (square of side L,
:math:`-\nabla^2\phi = 1`, :math:`\phi = 0` on the edges); above the cut-off squeeze number
:math:`\sigma_{sq} = 12 \mu \omega L^2 / (p_0 h_0^2) \sim \pi^2` the spring force dominates.

We sweep 1 kHz - 1 MHz with the finite element gap (the frequency enters two complex
scalars; K and M are assembled once), and read the film's damping ``c = -Im Z / omega`` and
stiffness ``k = -Re Z`` from the heave load ``Z = F / w``. The air at 1 atm and 10 um has a
Knudsen number of 0.007, just inside the no-slip range.

What it shows. Up to about 10 kHz (s < 0.7) both models give the classical damping. From
s ~ 1 (30 kHz) on, the film's inertia, which the Reynolds equation drops, appears as a
negative stiffness (an added mass) in the viscothermal model, and near 300 kHz the film
resonates (inertia against the gas spring): there the Reynolds damping is wrong by a factor
three. At 1 MHz the reduced frequency k = 0.18 leaves the model's validity range, which
:func:`~skfem_narrowgap.physics.parameters.check_validity` reports.

Rarefaction. At 1 atm the 10 um film has Kn = 0.0066; as the pressure falls towards 1 Pa the
no-slip Reynolds model keeps the damping at its continuum value (the viscosity does not
depend on pressure) until the gas spring takes over, while the transition model
(``rarefaction="transition"``, Veijola's effective viscosity) lets it fall with
``1 / (1 + 9.638 Kn^1.159)``.

The figure (:func:`visualize`) draws the damping and the stiffness against frequency -- the
stiffness on a symmetric-logarithmic axis, so that the viscothermal film's negative
stiffness shows below zero where the Reynolds film is a gas spring above it -- and the
damping at 1 kHz against the pressure (the Knudsen number on top), both wall models.

Results (module level): ``frequencies`` (Hz), ``damping`` and ``stiffness`` per model
(``"viscothermal"``, ``"reynolds"``), ``classical_damping`` (N s/m), ``shear_wave_numbers``;
``pressures`` (Pa), ``knudsen`` and ``damping_vs_pressure`` (N s/m at 1 kHz, ``"no-slip"``
and ``"transition"``).
"""

import warnings
from pathlib import Path

import numpy as np
from skfem import ElementQuad2

from skfem_narrowgap import (
    ModelValidityWarning,
    air,
    check_validity,
    rectangle_mesh,
    shear_wave_number,
)
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.gap.rigid_wall import RigidGapFE

side = 500e-6  # m
h0 = 10e-6  # m
gas = air(101325.0, 293.15)
frequencies = np.geomspace(1e3, 1e6, 31)  # Hz
omega = 2 * np.pi * frequencies

mesh = rectangle_mesh(side / 2, side / 2, 12, 12, "quad")
gap = GapFE(mesh, ElementQuad2(), h0=h0, gas=gas, open=("perimeter",))

damping, stiffness = {}, {}
for model in ("viscothermal", "reynolds"):
    heave = RigidGapFE(gap.with_parameters(model=model)).heave_load(omega)  # N/m
    damping[model] = -heave.imag / omega  # N s/m
    stiffness[model] = -heave.real  # N/m, > 0: a gas spring

classical_damping = 0.42173 * gas.viscosity * side**4 / h0**3  # N s/m
shear_wave_numbers = shear_wave_number(omega, h0, gas)
squeeze_numbers = 12 * gas.viscosity * omega * side**2 / (gas.mean_pressure * h0**2)
validity = check_validity(omega[-1], h0, side / 2, gas, warn=False)

# Rarefaction: the damping at 1 kHz from 1 atm to 1 Pa (Kn = 0.0066 ... 670), the Reynolds
# model with no-slip walls beside the transition model (Veijola's effective viscosity
# mu / (1 + 9.638 Kn^1.159), fitted to Kn = 880; the package warns beyond Kn = 10).
pressures = np.geomspace(101325.0, 1.0, 11)  # Pa
knudsen = np.array([air(p, 293.15).mean_free_path() / h0 for p in pressures])
damping_vs_pressure = {"no-slip": np.zeros(len(pressures)),
                       "transition": np.zeros(len(pressures))}
with warnings.catch_warnings():
    warnings.simplefilter("ignore", ModelValidityWarning)  # the Knudsen numbers above
    for i, p in enumerate(pressures):
        for key, rarefaction in (("no-slip", None), ("transition", "transition")):
            film = gap.with_parameters(gas=air(p, 293.15), model="reynolds",
                                       rarefaction=rarefaction)
            z = RigidGapFE(film).heave_load(omega[:1])[0]
            damping_vs_pressure[key][i] = -z.imag / omega[0]  # N s/m


def figure():
    """The figure of the results (matplotlib.figure.Figure), three panels: the film's damping
    c (uN s/m) and stiffness k (N/m) against frequency, and the damping at 1 kHz against the
    mean pressure (Pa, the Knudsen number on top) with no-slip walls and the transition
    model. The stiffness axis is symmetric-logarithmic (linear within +-0.01 N/m), so that
    the viscothermal film's negative stiffness (its inertia: an added mass) shows below zero
    beside the Reynolds gas spring above it."""
    import matplotlib.pyplot as plt

    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.4), constrained_layout=True)
    for model, style in (("viscothermal", "-"), ("reynolds", "--")):
        a1.semilogx(frequencies, damping[model] * 1e6, style, label=model)
        a2.plot(frequencies, stiffness[model], style, label=model)
    a1.axhline(classical_damping * 1e6, color="k", lw=0.8, ls=":",
               label="0.4217 μL⁴/h0³ (incompressible)")
    a1.set_xlabel("f (Hz)")
    a1.set_ylabel("damping c = -Im Z/ω (μN s/m)")
    a2.set_xscale("log")
    a2.set_yscale("symlog", linthresh=1e-2)
    a2.axhline(0.0, color="k", lw=0.8)
    a2.axhspan(-1e4, 0.0, color="tab:red", alpha=0.07, lw=0)
    a2.set_ylim(-1e4, 1e4)
    a2.text(0.03, 0.08, "k < 0: the film's inertia (an added mass)", transform=a2.transAxes,
            color="tab:red", fontsize=8)
    a2.text(0.03, 0.92, "k > 0: gas spring", transform=a2.transAxes, fontsize=8)
    a2.set_xlabel("f (Hz)")
    a2.set_ylabel("film stiffness k = -Re Z (N/m, symlog)")
    for key, style in (("no-slip", "o--"), ("transition", "s-")):
        a3.loglog(pressures, damping_vs_pressure[key] * 1e6, style, ms=4,
                  label=f"Reynolds, {key}")
    kn_p = knudsen[0] * pressures[0]  # Kn p0, Pa (Kn ~ 1/p0): p0 <-> Kn both ways

    def swap(x):
        with np.errstate(divide="ignore"):
            return kn_p / np.asarray(x, dtype=float)

    top = a3.secondary_xaxis("top", functions=(swap, swap))
    top.set_xlabel("Knudsen number Kn = λ/h0")
    a3.invert_xaxis()
    a3.set_xlabel("mean pressure p0 (Pa)")
    a3.set_ylabel(f"damping c at {frequencies[0]:g} Hz (μN s/m)")
    for ax in (a1, a2, a3):
        ax.grid(True, which="major", lw=0.3)
        ax.legend(fontsize=8, **({"loc": "upper left", "bbox_to_anchor": (0.0, 0.88)}
                                 if ax is a2 else {}))
    fig.suptitle(f"square plate {side * 1e6:g} μm, gap {h0 * 1e6:g} μm, air at 20 °C "
                 f"(1 atm unless the pressure is swept)")
    return fig


def visualize(filename: str | Path = "mems_squeeze_film.png") -> Path | None:
    """Save :func:`figure` as a PNG (returns its path); None without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure")
        return None
    fig = figure()
    path = Path(filename)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


if __name__ == "__main__":
    print(f"classical incompressible damping: {classical_damping:.5g} N s/m")
    print(f"{'f (Hz)':>10} {'s':>8} {'sigma_sq':>9} {'c visc':>11} {'c Reyn':>11} {'k visc':>9}")
    for i in range(0, len(frequencies), 5):
        print(f"{frequencies[i]:10.4g} {shear_wave_numbers[i]:8.4f} {squeeze_numbers[i]:9.3g} "
              f"{damping['viscothermal'][i]:11.5g} {damping['reynolds'][i]:11.5g} "
              f"{stiffness['viscothermal'][i]:9.4g}")
    for m in validity:
        print("at 1 MHz:", m)
    print(f"{'p0 (Pa)':>10} {'Kn':>8} {'c no-slip':>11} {'c transition':>13}  (1 kHz)")
    for p, kn, c0, c1 in zip(pressures, knudsen, damping_vs_pressure["no-slip"],
                             damping_vs_pressure["transition"], strict=True):
        print(f"{p:10.4g} {kn:8.3g} {c0:11.5g} {c1:13.5g}")
    print(f"figure: {visualize()}")
