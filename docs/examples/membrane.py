r"""A drum head over a narrow gap: a tensioned membrane, coupled to the air.

The story. A circular membrane of radius :math:`a` = 0.15 m (a 0.25 mm Mylar film, mass per
area :math:`\mu` = 0.35 kg/m^2, tensioned to :math:`T` = 3 kN/m on a rigid ring: a drum
head) lies 2 mm above a rigid plate; the air between them escapes at the rim. The membrane
is the package's :class:`~skfem_narrowgap.structures.membrane.Membrane` (a mesh with a named
rim, the tension and the mass per area: its two bilinear forms are written for it, a
:class:`~skfem_narrowgap.structures.custom.SkfemStructure` underneath). The coupled modes, the
reduced frequency sweep and the random vibration of a Kirchhoff plate work for it unchanged.
How far does the air lower the drum's modes, how much does it damp them, and does the head
hit the plate when the assembly is shaken at the GEVS qualification level?

The mathematics. The membrane's displacement :math:`w` (m, +z opens the gap), time dependence
:math:`\exp(i\omega t)`, obeys :math:`-T \nabla^2 w - \omega^2 \mu w = p` with :math:`w = 0` on
the rim; in weak form

.. math:: \int T \nabla w \cdot \nabla v \, dA - \omega^2 \int \mu w v \, dA = \int p v \, dA.

In vacuum its modes are :math:`J_m(j_{mn} r / a) \cos m\theta` at
:math:`f_{mn} = j_{mn} c / (2 \pi a)`, :math:`c = \sqrt{T/\mu}` = 92.6 m/s, with the Bessel
zeros :math:`j_{01}` = 2.4048, :math:`j_{11}` = 3.8317, :math:`j_{21}` = 5.1356 and
:math:`j_{02}` = 5.5201 (the first two axisymmetric modes are :math:`j_{01}` and
:math:`j_{02}`). Over the gap, the pressure :math:`P` obeys the narrow gap equation
:math:`h_0 B(s) \nabla^2 P + \omega^2 h_0 \rho_0 / (n p_0) P = -\omega^2 \rho_0 w` with
:math:`P = 0` at the open rim. A Bessel mode :math:`\phi` satisfies
:math:`\nabla^2 \phi = -k^2 \phi` (:math:`k = j_{mn}/a`) and vanishes on the rim, so
:math:`P = \alpha \phi` solves the gap equation exactly: each vacuum mode stays a mode of the
coupled system, and its complex frequency is a root of one scalar equation,

.. math:: T k^2 - \mu \omega^2 - \frac{\omega^2 \rho_0}{h_0 \left(B k^2 -
          \omega^2 \rho_0 / (n p_0)\right)} = 0 .

Incompressible and inviscid (:math:`B = 1`, :math:`n p_0 \to \infty`) the air adds the mass
:math:`\rho_0 a^2 / (h_0 j_{mn}^2)` per area, 2.3 kg/m^2 (6.7 times the film) for the first
mode: the air, not the film, is the drum's mass.

What it shows. The finite element membrane (P1 on 1024 triangles) gives the Bessel
frequencies to 0.2-0.8 % (the error falls as h^2: ``tests/structures/test_membrane.py``). Over
the gap the first mode drops from 236 Hz to 80.9 Hz, with a damping ratio of 6.3 %: 0.3 %
above the root of the equation above (80.65 Hz, 6.28 %), the membrane's own discretization
error. Its generalized added mass, 0.187 kg (the film weighs 0.025 kg), is 13 % above the
incompressible inviscid 0.166 kg: the viscous boundary layers add inertia. The (1,1) pair
drops less, from 376 Hz to 191.7 Hz (3.3 %): the added mass falls as :math:`1/j_{mn}^2`. The
reduced sweep needs 5 factorizations for 381 frequencies. Shaken with 14.1 g rms (GEVS
qualification) the centre of the head moves 0.41 mm rms, 0.11 mm rms relative to the plate:
a 3-sigma closure of 16 % of the 2 mm gap.

Results (module level): ``membrane`` (the structure), ``vacuum_hz`` and ``bessel_hz``
(Hz, the lowest six modes), ``panel`` (the :class:`~skfem_narrowgap.coupled.panel.CoupledPanel`),
``modes`` (:class:`~skfem_narrowgap.coupled.modes_result.CoupledModes`), ``dispersion_roots``
(complex rad/s, the scalar equation's root for each coupled mode), ``frequencies`` and
``receptance`` (Hz; m/N at ``force_point``), ``vibration`` (the
:class:`~skfem_narrowgap.launch.random_result.RandomResponse`).
"""

from pathlib import Path

import numpy as np
from scipy.optimize import newton
from scipy.special import jn_zeros
from skfem import ElementTriP1, MeshTri

from skfem_narrowgap import CoupledPanel, GapFE, Membrane, PointForce, air, coupled_modes
from skfem_narrowgap.fe.plates.vacuum import free_vacuum_modes
from skfem_narrowgap.launch import random_vibration
from skfem_narrowgap.launch.spectra import GEVS_COMPONENT_QUALIFICATION
from skfem_narrowgap.physics.narrow_gap import gap_coefficients

a = 0.15  # radius, m
tension = 3000.0  # T, N/m
mass_per_area = 0.35  # mu, kg/m^2 (0.25 mm Mylar, 1390 kg/m^3)
h0 = 2e-3  # gap width, m
gas = air(101325.0, 293.15)
wave_speed = np.sqrt(tension / mass_per_area)  # c, m/s

# ---- the membrane: a mesh of the disc with a named rim, its tension and mass per area
mesh = MeshTri.init_circle(4).scaled(a)
mesh = mesh.with_boundaries({"rim": mesh.boundary_facets()})
membrane = Membrane(mesh, tension, mass_per_area)  # P1 on the triangles
supports = {"rim": "w"}  # w = 0 on the rim

# ---- in vacuum: the lowest six modes against the Bessel zeros
labels = ["(0,1)", "(1,1)", "(1,1)", "(2,1)", "(2,1)", "(0,2)"]
zeros = np.array([jn_zeros(0, 1)[0], *[jn_zeros(1, 1)[0]] * 2, *[jn_zeros(2, 1)[0]] * 2,
                  jn_zeros(0, 2)[1]])
bessel_hz = zeros * wave_speed / (2 * np.pi * a)
free = np.setdiff1d(np.arange(membrane.ndofs), membrane.dofs_for(supports))
lam, _ = free_vacuum_modes(membrane.stiffness()[free][:, free],
                           membrane.mass()[free][:, free], 6)
vacuum_hz = np.sqrt(lam) / (2 * np.pi)

# ---- over the gap: the same mesh carries the pressure (P1), open at the rim
gap = GapFE(mesh, ElementTriP1(), h0=h0, gas=gas, open=("rim",))
panel = CoupledPanel(membrane, supports, gap)
modes = coupled_modes(panel, 3)


def dispersion_root(k: float, omega_start: complex) -> complex:
    """The root omega (rad/s) of the membrane-gap equation (module docstring) for the
    wavenumber k (1/m) of a Bessel mode, by the secant method from ``omega_start``."""
    rho, p0 = gas.density, gas.mean_pressure

    def residual(om):
        B, n = gap_coefficients(om, h0, gas)
        return (tension * k**2 - mass_per_area * om**2
                - om**2 * rho / (h0 * (B * k**2 - om**2 * rho / (n * p0))))

    return complex(newton(residual, omega_start, tol=1e-13, maxiter=100))


# each coupled mode continues a vacuum mode (its vacuum_mode index): its Bessel zero
mode_zeros = zeros[modes.vacuum_mode]
dispersion_roots = np.array([dispersion_root(j / a, om)
                             for j, om in zip(mode_zeros, modes.omega, strict=True)])
incompressible_added_mass = gas.density * a**2 / (h0 * mode_zeros**2)  # kg/m^2

# ---- a transfer function by the reduced sweep: receptance at an off-centre point
force_point = (0.05, 0.03)  # m
frequencies = np.linspace(20.0, 400.0, 381)  # Hz
response = panel.harmonic_response(frequencies, PointForce(force_point),
                                   plate_points=[force_point], method="rom", fields=False)
receptance = response.transfer()[:, 0]  # m/N

# ---- GEVS qualification random vibration (base motion of ring and plate together)
vibration = random_vibration(panel, GEVS_COMPONENT_QUALIFICATION, points=[(0.0, 0.0)])


def visualize(filename: str | Path = "membrane.png") -> Path | None:
    """The coupled mode shapes (Re w) and the receptance |w/F| (PNG); None without
    matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.tri import Triangulation
    except ImportError:
        print("matplotlib is not installed: no figure")
        return None
    fig = plt.figure(figsize=(12, 6.5), constrained_layout=True)
    grid = fig.add_gridspec(2, len(modes))
    tri = Triangulation(mesh.p[0], mesh.p[1], mesh.t.T)
    for j in range(len(modes)):
        ax = fig.add_subplot(grid[0, j])
        w = membrane.face.vertex_values(modes.plate_shapes[0][:, j]).real
        lim = np.abs(w).max()
        ax.tricontourf(tri, w, levels=np.linspace(-lim, lim, 21), cmap="RdBu_r")
        ax.set_aspect("equal")
        ax.set_axis_off()
        ax.set_title(f"{modes.frequency_hz[j]:.1f} Hz, xi = {100 * modes.damping_ratio[j]:.1f} %"
                     f"\n(vacuum {modes.vacuum_frequency_hz[j]:.1f} Hz)", fontsize=10)
    ax = fig.add_subplot(grid[1, :])
    ax.semilogy(frequencies, np.abs(receptance))
    for f in modes.frequency_hz:
        ax.axvline(f, color="C3", ls=":", lw=1)
    ax.set_xlabel("f (Hz); dotted: the coupled modes")
    ax.set_ylabel(f"|w / F| at {force_point} m (m/N)")
    fig.suptitle(f"membrane a = {a} m, T = {tension:g} N/m, mu = {mass_per_area} kg/m², "
                 f"{h0 * 1e3:g} mm over a plate")
    path = Path(filename)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


if __name__ == "__main__":
    print(f"{membrane}; c = sqrt(T/mu) = {wave_speed:.2f} m/s")
    print(f"{'mode':>6} {'FE (Hz)':>9} {'Bessel (Hz)':>12} {'error':>9}")
    for label, f, fb in zip(labels, vacuum_hz, bessel_hz, strict=True):
        print(f"{label:>6} {f:9.2f} {fb:12.2f} {f / fb - 1:9.2%}")
    print(f"\nover a {h0 * 1e3:g} mm gap: {panel}")
    print(f"{'f_vac (Hz)':>10} {'f (Hz)':>8} {'xi (%)':>7} {'root (Hz)':>10} {'xi root':>8} "
          f"{'m_a (kg)':>9} {'rho a^2/(h0 j^2) A (kg)':>24}")
    area = np.pi * a**2
    for j in range(len(modes)):
        root = dispersion_roots[j]
        print(f"{modes.vacuum_frequency_hz[j]:10.2f} {modes.frequency_hz[j]:8.2f} "
              f"{100 * modes.damping_ratio[j]:7.2f} {abs(root) / (2 * np.pi):10.2f} "
              f"{100 * root.imag / abs(root):8.2f} {modes.added_mass[j]:9.4f} "
              f"{incompressible_added_mass[j] * area:24.4f}")
    i = int(np.argmax(np.abs(receptance)))
    print(f"\nlargest |w/F| at {force_point} m: {abs(receptance[i]):.3e} m/N at "
          f"{frequencies[i]:.0f} Hz ({response.factorizations} factorizations for "
          f"{frequencies.size} frequencies)")
    print(f"\n{vibration}")
    print(f"figure: {visualize()}")
