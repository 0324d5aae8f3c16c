r"""A flexible solar panel from a Gmsh mesh: complex modes and a transfer function.

The story. The flexible panel of the paper's section 4.4 (1.675 m x 1.25 m, 2.35 kg, the
equivalent plate of a honeycomb panel) is stowed 10 mm from the satellite wall. On the
launcher it is held at its two short sides (hinges and hold-downs: simply supported) and its
long sides are free. In the paper all four edges of the air gap are open. Here the lower long
edge, ``y = -l_y``, runs along the hinge line, where a closure strip seals the gap: that edge
is *closed*, the other three stay *open*. How much does one sealed edge change the first
modes, their damping and the panel's response to a force?

The outline is meshed in Gmsh (``meshes/flexible_panel_tri.geo``: 526 unstructured triangles)
with the physical curves ``left``, ``right`` (the short, supported sides), ``bottom`` and
``top`` (the long, free sides), read through meshio with
:func:`~skfem_narrowgap.fe.meshes.read.load_mesh`. The same triangles carry the plate (Morley
elements, the non-conforming Kirchhoff triangle, whose DOFs are w at the vertices and the normal
slope at the edge midpoints) and the gap pressure (P1).

The mathematics. With the plate DOFs U (w in m, +w opens the gap) and the pressure DOFs P
(Pa), the coupled system of the paper's eq. (35), in the complex-symmetric form of
:mod:`skfem_narrowgap.coupled.panel`, is

.. math::

    \begin{bmatrix} K_s - \omega^2 M_s & -C^T \\ -C & G(\omega) \end{bmatrix}
    \begin{Bmatrix} U \\ P \end{Bmatrix} = \begin{Bmatrix} F \\ 0 \end{Bmatrix},
    \qquad G(\omega) = \frac{h_0 B(s)}{\omega^2 \rho_0} K_a - \frac{h_0}{n p_0} M_a,

with P = 0 on the open edges and the natural condition :math:`\partial P / \partial n = 0`
on the closed one. Its complex eigenvalues :math:`\omega` (:math:`\det T(\omega) = 0`,
:func:`~skfem_narrowgap.coupled.modes.coupled_modes`) give the natural frequency
:math:`f = |\omega| / 2\pi`, the damping ratio :math:`\xi = \operatorname{Im}\omega /
|\omega|` and the generalized added mass :math:`m_a = m_{gen}(\omega_{vac}^2 / |\omega|^2 -
1)` of each mode (mode shapes at unit mean-square displacement, so that :math:`m_{gen}` is
the panel mass). A unit point force F at :math:`x_F = (0.5, 0.4)` m, near a free corner,
gives the driving-point receptance :math:`H(f) = w(x_F) / F` (m/N) and the gap pressure at
the panel's centre per newton.

What it shows. With all edges open the Gmsh/Morley model gives the paper's numbers: the
first mode falls from 33.0 Hz in vacuum to 10.2 Hz, with a damping ratio of 3.4 % and a
generalized added mass of 22 kg (nine times the panel). Sealing the hinge edge doubles the
added mass to 46 kg: the air that escaped through that edge now has to flow the long way,
parallel to it, to the short sides. The first mode drops to 7.3 Hz and its damping rises to
4.3 %. The second mode, a rocking about the panel's long axis (w antisymmetric in y), pumps
air out through both long edges; with one of them sealed it drops from 36.0 Hz to 27.3 Hz.
The receptance peaks sit at the eigenfrequencies and move with them.

Results (module level): ``mesh``, ``plate``, ``vacuum_hz`` (Hz, the plate's first modes in
vacuum), ``systems`` and ``modes`` (dicts ``"open"`` / ``"closed"`` ->
:class:`~skfem_narrowgap.coupled.panel.CoupledPanel` /
:class:`~skfem_narrowgap.coupled.modes_result.CoupledModes`),
``frequencies`` (Hz), ``receptance`` (dict -> complex H in m/N at ``force_point``) and
``centre_pressure`` (dict -> complex Pa/N at the centre). ``visualize()`` draws the closed
case's mode shapes and both receptances.
"""

from pathlib import Path

import numpy as np

from skfem_narrowgap.coupled.loads import PointForce
from skfem_narrowgap.coupled.modes import coupled_modes
from skfem_narrowgap.coupled.panel import CoupledPanel
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.meshes.read import load_mesh
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.fe.plates.vacuum import vacuum_modes
from skfem_narrowgap.paper.flexible_panel import PANEL_BCS, panel_material
from skfem_narrowgap.physics.gas import PAPER_AIR

MESH_FILE = Path(__file__).resolve().parents[2] / "meshes" / "flexible_panel_tri.msh"
EDGES = ("left", "right", "bottom", "top")

h0 = 10e-3  # gap width, m
n_modes = 3
force_point = (0.5, 0.4)  # m, near the free corner (0.8375, 0.625)
frequencies = np.linspace(1.0, 70.0, 346)  # Hz

# the gap outline from Gmsh; load_mesh checks that the four named edges are there
mesh = load_mesh(MESH_FILE, boundaries=EDGES)

# the plate on the same triangles: Morley elements, the equivalent plate of eq. (37),
# simply supported on the short sides (PANEL_BCS = {"left": ..., "right": ...})
plate = Plate(mesh, panel_material())
vacuum_hz = vacuum_modes(plate, PANEL_BCS, n_modes)[0]

# the two gaps: all edges open (the paper), or the hinge edge "bottom" sealed
gaps = {
    "open": GapFE(mesh, h0=h0, gas=PAPER_AIR, open=EDGES),
    "closed": GapFE(mesh, h0=h0, gas=PAPER_AIR, open=("left", "right", "top"),
                    closed=("bottom",)),
}
systems = {name: CoupledPanel(plate, PANEL_BCS, gap) for name, gap in gaps.items()}

# complex modes, and the response to a unit point force
modes = {name: coupled_modes(system, n_modes) for name, system in systems.items()}
receptance, centre_pressure = {}, {}
for name, system in systems.items():
    response = system.harmonic_response(frequencies, PointForce(force_point),
                                        plate_points=np.array([force_point]).T,
                                        pressure_points=np.array([[0.0], [0.0]]),
                                        fields=False)
    receptance[name] = response.transfer()[:, 0]  # m/N
    centre_pressure[name] = response.p[:, 0] / response.load_amplitude  # Pa/N


def visualize(filename: str | Path = "coupled_plate_from_gmsh.png") -> Path | None:
    """Mode shapes (Re w, sealed edge) and receptances |w/F| of both gaps (PNG).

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
    fig = plt.figure(figsize=(12, 7.5), constrained_layout=True)
    grid = fig.add_gridspec(2, n_modes, height_ratios=(1, 1.15))
    tri = Triangulation(mesh.p[0], mesh.p[1], mesh.t.T)
    m = modes["closed"]
    for j in range(n_modes):
        ax = fig.add_subplot(grid[0, j])
        w = m.plate_shapes[0][plate.w_dofs, j].real  # vertex values of w
        lim = np.abs(w).max()
        ax.tricontourf(tri, w, levels=np.linspace(-lim, lim, 21), cmap="RdBu_r")
        ax.plot([-0.8375, 0.8375], [-0.625, -0.625], "k-", lw=4, solid_capstyle="butt")
        ax.plot(*force_point, "k*", ms=10)
        ax.set_aspect("equal")
        ax.set_title(f"mode {j + 1}: {m.frequency_hz[j]:.2f} Hz, "
                     f"xi = {100 * m.damping_ratio[j]:.1f} %\n"
                     f"(vacuum {m.vacuum_frequency_hz[j]:.1f} Hz)", fontsize=10)
        ax.set_xlabel("x (m)")
        if j == 0:
            ax.set_ylabel("y (m); sealed edge in black")
    ax = fig.add_subplot(grid[1, :])
    for name, style in (("open", "C0-"), ("closed", "C3-")):
        label = "all edges open" if name == "open" else "hinge edge (y = -ly) sealed"
        ax.semilogy(frequencies, np.abs(receptance[name]), style, label=label)
        for f in modes[name].frequency_hz:
            ax.axvline(f, color=style[:2], ls=":", lw=1)
    for f in vacuum_hz[vacuum_hz < frequencies[-1]]:
        ax.axvline(f, color="0.5", ls="--", lw=0.8)
    ax.set_xlim(0, frequencies[-1])
    ax.set_xlabel("f (Hz); dotted: |omega|/2 pi of the coupled modes, dashed: vacuum modes")
    ax.set_ylabel(f"|w / F| at ({force_point[0]:g}, {force_point[1]:g}) m (m/N)")
    ax.legend()
    fig.suptitle(f"Flexible panel of section 4.4 from Gmsh (Morley, {mesh.nelements} "
                 f"triangles), h0 = {h0 * 1e3:g} mm")
    path = Path(filename)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


if __name__ == "__main__":
    from skfem_narrowgap.io.export import write_modes

    print(f"mesh: {mesh.nelements} triangles, edges {sorted(mesh.boundaries)}")
    print(f"plate: {plate.ndofs} Morley DOFs, vacuum modes {np.round(vacuum_hz, 3)} Hz")
    for name, m in modes.items():
        print(f"\n{name}: {systems[name]}")
        print(f"{'mode':>4} {'f_vac (Hz)':>11} {'f (Hz)':>9} {'xi (%)':>8} {'m_a (kg)':>9}")
        for j in range(len(m)):
            print(f"{j + 1:4d} {m.vacuum_frequency_hz[j]:11.3f} {m.frequency_hz[j]:9.3f} "
                  f"{100 * m.damping_ratio[j]:8.3f} {m.added_mass[j]:9.2f}")
        i = int(np.argmax(np.abs(receptance[name])))
        print(f"largest |w/F| = {abs(receptance[name][i]):.3e} m/N at {frequencies[i]:.2f} Hz")
    paths = write_modes("coupled_plate_from_gmsh_modes", systems["closed"], modes["closed"])
    print("\nParaView files:", ", ".join(str(p) for p in paths))
    print(f"figure: {visualize()}")
