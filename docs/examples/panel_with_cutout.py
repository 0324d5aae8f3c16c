r"""A panel outline scripted in Python: a solar panel with a hold-down hole.

The story. A stowed solar panel, 1.0 m x 0.8 m, is held 4 mm from the satellite wall. Near
one corner a hold-down bolt passes through a hole of 40 mm radius. Does the hole matter for
the air load? If the hole is open (the bolt is thinner than the hole), air escapes through
it too; if it is sealed (a bushing fills it), it is a closed edge. We build the gap mesh in
a few lines of numpy -- an "O-grid" of quadrilaterals, mapping the rings around the hole
onto the panel's rectangle -- name its edges, and compare the two cases at 5 Hz heave.

The mathematics. The gap pressure P solves the narrow gap equation (13) with P = 0 on the
open outer edges (all four here),

.. math::  \nabla^2 P + \frac{\omega^2 \gamma}{c_0^2 n B} P = -\frac{\rho_0\omega^2}{h_0 B} W,
           \qquad W = w\ \text{(heave)},

and either P = 0 (open) or :math:`\partial P / \partial n = 0` (sealed) on the hole's rim.
The heave load :math:`Z = F/w = \omega^2 m_a - i\omega c` gives the added mass
:math:`m_a` and the damping coefficient c.

Check. A sealed hole only removes its area from the gap, so the sealed panel's load lies
close to the analytical series for the full rectangle (section 3.1); opening the hole
relieves the pressure where it is largest and lowers both mass and damping.

Results (module level): ``mesh``, ``loads`` (dict: "open", "sealed" -> Z in N/m),
``added_mass`` and ``damping`` dicts, ``series_load`` (N/m, the rectangle without hole).
"""

from pathlib import Path

import numpy as np
from skfem import ElementQuad2, MeshQuad

from skfem_narrowgap import PAPER_AIR, translating_panel_force
from skfem_narrowgap.fe.gap.gap_fe import GapFE

lx, ly = 0.5, 0.4  # half-lengths of the panel, m
hole_center, hole_radius = np.array([0.3, 0.2]), 0.04  # m
h0, frequency = 4e-3, 5.0  # m, Hz
omega = 2 * np.pi * frequency


def o_grid(n_around: int = 24, n_radial: int = 16, grading: float = 1.6) -> MeshQuad:
    """Quadrilaterals between the hole's rim (t = 0) and the rectangle (t = 1).

    Each ray from the hole's centre meets the rectangle once; ``n_around`` points per side
    of the rectangle keep its corners as nodes; rings crowd towards the hole (``grading``).
    """
    corners = np.array([[lx, ly], [-lx, ly], [-lx, -ly], [lx, -ly]]) - hole_center
    a0 = np.unwrap(np.arctan2(corners[:, 1], corners[:, 0]))
    angles = np.concatenate([np.linspace(a0[i], a0[i + 1] if i < 3 else a0[0] + 2 * np.pi,
                                         n_around, endpoint=False) for i in range(4)])
    ray = np.vstack([np.cos(angles), np.sin(angles)])
    # distance along each ray to the rectangle: the nearest of the four edges it meets
    with np.errstate(divide="ignore"):
        tx = np.where(ray[0] > 0, lx - hole_center[0], -lx - hole_center[0]) / ray[0]
        ty = np.where(ray[1] > 0, ly - hole_center[1], -ly - hole_center[1]) / ray[1]
    reach = np.minimum(np.abs(tx), np.abs(ty))
    t = np.linspace(0, 1, n_radial + 1) ** grading
    r = hole_radius + np.outer(t, reach - hole_radius)  # (rings, rays)
    x = hole_center[:, None, None] + r[None] * ray[:, None, :]
    n_rays = angles.size
    p = x.reshape(2, -1)
    i, j = np.meshgrid(np.arange(n_radial), np.arange(n_rays), indexing="ij")
    node = lambda ii, jj: ii * n_rays + jj % n_rays  # noqa: E731
    quads = np.array([node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)])
    mesh = MeshQuad(p, quads.reshape(4, -1))
    return mesh.with_boundaries({
        "hole": lambda x: np.hypot(x[0] - hole_center[0], x[1] - hole_center[1])
        < hole_radius * (1 + 1e-9),
        "left": lambda x: np.isclose(x[0], -lx), "right": lambda x: np.isclose(x[0], lx),
        "bottom": lambda x: np.isclose(x[1], -ly), "top": lambda x: np.isclose(x[1], ly),
    })


mesh = o_grid()
outer = ("left", "right", "bottom", "top")
gaps = {
    "open": GapFE(mesh, ElementQuad2(), h0=h0, open=outer + ("hole",)),
    "sealed": GapFE(mesh, ElementQuad2(), h0=h0, open=outer, closed=("hole",)),
}
loads = {name: g.force(omega, 1.0) for name, g in gaps.items()}  # F / w, N/m
added_mass = {name: z.real / omega**2 for name, z in loads.items()}  # kg
damping = {name: -z.imag / omega for name, z in loads.items()}  # N s/m
series_load = translating_panel_force(omega, h0, lx, ly, PAPER_AIR)  # no hole
pressure = gaps["open"].pressure(omega, 1e-3)  # 1 mm heave, for the figure


def visualize(filename: str | Path = "panel_with_cutout.png") -> Path | None:
    """The mesh and |P| for 1 mm heave with the hole open (PNG); None without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.tri import Triangulation
    except ImportError:
        print("matplotlib is not installed: no figure")
        return None
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for quad in mesh.t.T:
        xy = mesh.p[:, np.append(quad, quad[0])]
        a1.plot(xy[0], xy[1], "k-", lw=0.3)
    a1.set_title("O-grid gap mesh, hole at (0.3, 0.2) m")
    fine, values = gaps["open"].basis.refinterp(np.abs(pressure.dofs), nrefs=2)
    tri = Triangulation(fine.p[0], fine.p[1], np.vstack([fine.t[[0, 1, 2]].T,
                                                           fine.t[[0, 2, 3]].T]))
    cs = a2.tricontourf(tri, values, levels=20)
    fig.colorbar(cs, ax=a2, label="|P| (Pa)")
    a2.set_title(f"|P|, 1 mm heave at {frequency:g} Hz, h0 = {h0 * 1e3:g} mm, hole open")
    for ax in (a1, a2):
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    path = Path(filename)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


if __name__ == "__main__":
    print(f"mesh: {mesh.t.shape[1]} quadrilaterals, boundaries {sorted(mesh.boundaries)}")
    print(f"series, no hole: added mass {series_load.real / omega**2:.4f} kg, damping "
          f"{-series_load.imag / omega:.4f} N s/m")
    for name in gaps:
        print(f"hole {name:>6}: added mass {added_mass[name]:.4f} kg, damping "
              f"{damping[name]:.4f} N s/m")
    print(f"figure: {visualize()}")
