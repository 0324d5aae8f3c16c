r"""Gap pressure under a panel read from a Gmsh mesh: heave and tilt at 20 Hz.

The story. The translating panel of the paper's experiments (0.98 m x 0.98 m) hangs 3 mm
above a rigid wall. Its outline is meshed in Gmsh (``meshes/translating_panel_tri.geo``),
the four edges are physical curves ``left``, ``right``, ``bottom`` and ``top``: the air
escapes at all four, so all four are named *open*. The panel moves as a rigid plate,
heaving 1 mm and tilting 2 mrad about its central axis x = 0,

.. math::  W(x, y) = w + \alpha x, \qquad w = 1\,\mathrm{mm}, \quad \alpha = 2\,\mathrm{mrad},

at f = 20 Hz, time dependence :math:`e^{i\omega t}`, W > 0 opening the gap.

The mathematics. The pressure perturbation P (Pa) solves the narrow gap equation (13)

.. math::  \nabla^2 P + \frac{\omega^2 \gamma}{c_0^2\, n\, B(s)} P
           = -\frac{\rho_0 \omega^2}{h_0 B(s)} W, \qquad P = 0 \text{ on the open edges},

with the viscous function B(s) (eq. 8) and the polytropic constant n (eq. 9) at the shear
wave number :math:`s = h_0 \sqrt{\rho_0 \omega / \mu}`. Its finite element form is
:math:`[h_0 B K - \omega^2 h_0 \rho_0 / (n p_0) M] P = \omega^2 \rho_0 C W`: K and M are
assembled once, the frequency enters through two complex scalars. The air loads on the
panel in the sense of +w and +alpha are :math:`F = \int P\,dA` and
:math:`M_\alpha = \int x P\,dA`; :math:`F / w = \omega^2 m_a - i \omega c` defines the added
mass :math:`m_a` and the squeeze-film damping c.

Results (module level): ``pressure`` (the solution), ``force`` (N), ``moment_alpha`` and
``moment_beta`` (N m), ``shear_wave_number_s``, ``added_mass`` (kg) and ``damping`` (N s/m)
of the heave. ``visualize()`` draws the in-phase and out-of-phase pressure.
"""

from pathlib import Path

import numpy as np
from skfem import ElementTriP2

from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.meshes.read import load_mesh
from skfem_narrowgap.physics.gas import PAPER_AIR
from skfem_narrowgap.physics.narrow_gap import shear_wave_number

MESH_FILE = Path(__file__).resolve().parents[2] / "meshes" / "translating_panel_tri.msh"
OPEN_EDGES = ("left", "right", "bottom", "top")

h0 = 3e-3  # mean gap width, m
frequency = 20.0  # Hz
omega = 2 * np.pi * frequency  # rad/s
w, alpha, beta = 1e-3, 2e-3, 0.0  # heave (m), rotations about x = 0 and y = 0 (rad)

# the mesh, its edges by name (load_mesh checks they exist), the gap with quadratic pressure
mesh = load_mesh(MESH_FILE, boundaries=OPEN_EDGES)
gap = GapFE(mesh, ElementTriP2(), h0=h0, gas=PAPER_AIR, model="viscothermal",
            open=OPEN_EDGES)

# the prescribed wall motion, the pressure, the loads
pressure = gap.pressure(omega, lambda x, y: w + alpha * x + beta * y)
force, moment_alpha, moment_beta = pressure.loads

shear_wave_number_s = float(shear_wave_number(omega, h0, PAPER_AIR))
heave_load = gap.force(omega, 1.0)  # F / w for a pure heave, N/m
added_mass = heave_load.real / omega**2  # kg
damping = -heave_load.imag / omega  # N s/m


def visualize(filename: str | Path = "gap_pressure_from_gmsh.png") -> Path | None:
    """Write the in-phase (Re P) and out-of-phase (Im P) gap pressure to ``filename`` (PNG).

    Returns the path written, or None if matplotlib is not installed.
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.tri import Triangulation
    except ImportError:
        print("matplotlib is not installed: no figure")
        return None
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.4), constrained_layout=True)
    for ax, part, title in ((axes[0], pressure.dofs.real, "Re P (in phase with W)"),
                            (axes[1], pressure.dofs.imag, "Im P (viscous, out of phase)")):
        fine, values = gap.basis.refinterp(part, nrefs=2)  # the P2 field on a finer mesh
        tri = Triangulation(fine.p[0], fine.p[1], fine.t.T)
        cs = ax.tricontourf(tri, values, levels=20, cmap="RdBu_r")
        fig.colorbar(cs, ax=ax, label="Pa")
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    fig.suptitle(f"h0 = {h0 * 1e3:g} mm, f = {frequency:g} Hz, s = {shear_wave_number_s:.2f}: "
                 f"F = {force:.4g} N, M_alpha = {moment_alpha:.4g} N m")
    path = Path(filename)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


if __name__ == "__main__":
    print(gap)
    print(f"shear wave number s = {shear_wave_number_s:.3f}")
    print(f"F       = {force:.6g} N")
    print(f"M_alpha = {moment_alpha:.6g} N m")
    print(f"M_beta  = {moment_beta:.3g} N m (zero by symmetry)")
    print(f"heave: added mass {added_mass:.4g} kg, damping {damping:.4g} N s/m")
    print(f"figure: {visualize()}")
