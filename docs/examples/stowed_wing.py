r"""A stowed wing at launch: three panels on four hold-downs under random vibration and noise.

The story. A solar wing is stowed as a stack of three panels against the spacecraft wall,
5 mm between neighbours and between the innermost panel and the wall, clamped together at
its four corners by hold-downs that go through the stack to the spacecraft. During launch
the spacecraft shakes it (a random base acceleration, here the GEVS component qualification
levels, 14.1 g rms, 20-2000 Hz) and the fairing noise loads the outer panel (a diffuse field
of 140 dB overall, one-third octave bands). The structures engineer signs off how far the
panels move, whether neighbours touch (the 3-sigma closure of each gap against its 5 mm),
and what the hold-downs carry -- with the air in the gaps, with air that has mass but no
viscosity, and in vacuum (the thermal-vacuum test, or a model that leaves the air out).

The model. Each panel is the flexible panel of section 4.4 of the paper (1.675 m x 1.25 m,
2.35 kg; :func:`~skfem_narrowgap.paper.flexible_panel.panel_material`) on a 6 x 6 BFS mesh,
held at its corners (rigid hold-downs, w = 0 relative to the base), with a structural loss
factor of 0.02 (a damping ratio of 1 % in vacuum). The three gaps are
:class:`~skfem_narrowgap.fe.gap.gap_fe.GapFE` in the paper's air, open at all edges
(:class:`~skfem_narrowgap.coupled.stack.PanelStack`). The random responses come from the
harmonic response sampled adaptively until every RMS has converged to 1 %
(:mod:`skfem_narrowgap.launch`); the noise is integrated over 20 Hz - 2 kHz, which the mesh
resolves acoustically.

What it shows. In vacuum the three identical panels have their first mode at 29.8 Hz and,
shaken through rigid hold-downs, move as one: gaps 1 and 2 do not close at all, while the
innermost panel swings 12 mm (3 sigma) towards the wall, two and a half times its gap -- it
would hit the wall. The air changes everything: it couples the panels (their first modes at
3.6, 5.1 and 13.4 Hz), loads them with many times their own mass and damps them at 7-17 %,
so that the closures fall to 5-9 % of the gaps. Inviscid air (mass, no viscosity) shows what
the damping does: the closures roughly double. Under the 140 dB noise, which pushes only the
outer panel, the vacuum panel alone moves (28 mm, 5.7 times its gap), the air shares the
load with the panels inside it and its damping again keeps every gap open.
"""

import json
import warnings
from pathlib import Path

from skfem_narrowgap import GapFE, HoldDowns, PanelStack, Plate, coupled_modes, rectangle_mesh
from skfem_narrowgap.launch.acoustic_noise import acoustic_response
from skfem_narrowgap.launch.bands import EXAMPLE_FAIRING_140DB
from skfem_narrowgap.launch.spectra import GEVS_COMPONENT_QUALIFICATION
from skfem_narrowgap.launch.vibration import random_vibration
from skfem_narrowgap.paper.flexible_panel import panel_material

LX, LY = 0.8375, 0.625           # half-lengths of a panel, m
H0 = 5e-3                        # every gap, m
LOSS_FACTOR = 0.02
CORNERS = [(-LX, -LY), (LX, -LY), (LX, LY), (-LX, LY)]
CENTRE = [(0.0, 0.0)]            # where the displacements and gap closures are reported
GAPS = {"gap 0": ("w 0", "base"), "gap 1": ("w 1", "w 0"), "gap 2": ("w 2", "w 1")}
WIDTHS = dict.fromkeys(GAPS, H0)
TOL = 1e-2                       # relative accuracy of every RMS
# the 6 x 6 mesh's face quadrature resolves the sound's wavelength up to 2.8 kHz; extending the
# band from 2 to 2.8 kHz changes the gap closures by 0.07 % (their PSD falls like f^-4 beyond
# the modes)
NOISE_BAND = (20.0, 2000.0)      # Hz

mesh = rectangle_mesh(LX, LY, 6, 6)
panels = [Plate(mesh, panel_material()) for _ in range(3)]   # from the wall outwards
hold_downs = HoldDowns(CORNERS)                               # rigid, through all panels
wings = {
    "viscothermal air": PanelStack(panels, None, [GapFE(mesh, h0=H0) for _ in range(3)],
                                   hold_downs=hold_downs, loss_factor=LOSS_FACTOR),
    "inviscid air": PanelStack(panels, None,
                               [GapFE(mesh, h0=H0, model="inviscid") for _ in range(3)],
                               hold_downs=hold_downs, loss_factor=LOSS_FACTOR),
    "vacuum": PanelStack(panels, None, None, hold_downs=hold_downs, loss_factor=LOSS_FACTOR),
}

results = {}
with warnings.catch_warnings():
    # the narrow-gap model's reduced frequency passes 0.1 above about 1.1 kHz in a 5 mm gap:
    # the displacements come from the modes far below it
    warnings.filterwarnings("ignore", message="reduced frequency")
    for name, wing in wings.items():
        modes = coupled_modes(wing, 3)
        vibration = random_vibration(wing, GEVS_COMPONENT_QUALIFICATION, points=CENTRE,
                                     gaps=GAPS, gap_widths=WIDTHS, acceleration=True, tol=TOL)
        noise = acoustic_response(wing, EXAMPLE_FAIRING_140DB, points=CENTRE, plate=2,
                                  gaps=GAPS, gap_widths=WIDTHS, tol=TOL, band=NOISE_BAND)
        results[name] = {"modes": modes, "vibration": vibration, "noise": noise}

print(f"{'':18s} {'f1, f2, f3 (Hz)':>22s} {'damping (%)':>18s}   3-sigma gap closure / 5 mm")
print(f"{'':18s} {'':>22s} {'':>18s}   {'GEVS random':>20s} {'140 dB noise':>20s}")
for name, r in results.items():
    f = ", ".join(f"{x:.2f}" for x in r["modes"].frequency_hz)
    xi = ", ".join(f"{100 * x:.1f}" for x in r["modes"].damping_ratio)
    closure = {k: " ".join(f"{100 * r[k].closure(g)[0]:5.1f}" for g in GAPS)
               for k in ("vibration", "noise")}
    print(f"{name:18s} {f:>22s} {xi:>18s}   {closure['vibration']:>20s} {closure['noise']:>20s}")
force = results["viscothermal air"]["vibration"].rms["F hold-down plate 0"][0]
print(f"hold-down force on the inner panel (viscothermal air, GEVS): {force:.1f} N rms per corner")


def write_outputs(directory: Path) -> list[Path]:
    """The RMS values as JSON and the gap-closure PSDs as one PNG per case and load."""
    directory.mkdir(parents=True, exist_ok=True)
    data = {name: {k: r[k].to_dict() for k in ("vibration", "noise")}
            for name, r in results.items()}
    out = [directory / "stowed_wing.json"]
    out[0].write_text(json.dumps(data, allow_nan=False))
    for name, r in results.items():
        for k in ("vibration", "noise"):
            path = directory / f"stowed_wing_{k}_{name.split()[0]}.png"
            r[k].plot(list(GAPS), path=path)
            out.append(path)
    return out


if __name__ == "__main__":
    for path in write_outputs(Path.cwd()):
        print("wrote", path)
