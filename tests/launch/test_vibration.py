"""Launch loads on coupled panels (launch/vibration.py, launch/acoustic_loads.py,
launch/acoustic_noise.py).

References, independent of the launch code:

* Miles' equation with the coupled mode's frequency, damping ratio and added mass
  (``coupled_modes``) for a stiff plate on four corner springs over a wide gap (its heave
  mode); tolerance zeta (derived in ``test_miles_on_a_panel``);
* the public harmonic response with ``OuterPressure(p=plane wave)`` for the reciprocity
  shortcut, and with a uniform ``OuterPressure`` on a fine uniform grid for the acoustic RMS;
* the sphere average sin(kr)/(kr) (numpy's sinc) for the plane-wave directions;
* the joint acceptance of simply supported modes by direct 4-D Gauss-Legendre integration of
  the sin(kr)/(kr) kernel (no plane waves), and its k -> 0 limit (2/pi)^4 for mode (1, 1).
"""

import math
import warnings

import numpy as np
import pytest

from skfem_narrowgap.coupled.loads import BaseMotion, OuterPressure
from skfem_narrowgap.coupled.modes import coupled_modes
from skfem_narrowgap.coupled.panel import CoupledPanel
from skfem_narrowgap.coupled.response import probe_outputs
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.fe.plates.material import PlateMaterial
from skfem_narrowgap.launch.acoustic_loads import (
    acoustic_transfer,
    diffuse_directions,
    joint_acceptance,
    plane_wave_responses,
)
from skfem_narrowgap.launch.acoustic_noise import acoustic_response
from skfem_narrowgap.launch.bands import BandSpectrum
from skfem_narrowgap.launch.spectra import G0, AccelerationSpectrum
from skfem_narrowgap.launch.vibration import default_gaps, random_vibration

LX, LY = 0.6, 0.4  # half-widths, m
AREA = 4 * LX * LY
MASS, K_TOTAL = 2.5, 9000.0  # kg, N/m: vacuum heave at 9.55 Hz
CORNERS = [(-LX, -LY), (LX, -LY), (LX, LY), (-LX, LY)]


def spring_panel(h0, n=8):
    mesh = rectangle_mesh(LX, LY, n, n)
    mat = PlateMaterial(1e7 * np.array([[1.0, 0.3, 0.0], [0.3, 1.0, 0.0], [0.0, 0.0, 0.35]]),
                        MASS / AREA)
    plate = Plate(mesh, mat)
    for xy in CORNERS:
        plate.add_spring(xy, K_TOTAL / 4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return CoupledPanel(plate, None, GapFE(mesh, h0=h0))


@pytest.fixture(scope="module")
def panel():
    return spring_panel(20e-3)


@pytest.mark.parametrize("h0", [20e-3, 30e-3])
@pytest.mark.slow
def test_miles_on_a_panel(h0):
    """The heave mode of a stiff plate on springs over a gap: the plate's mass m is driven by
    m a, the mode has the mass m + m_a (air) and the damping ratio zeta of the complex root,
    so Miles gives the relative displacement z_rms = m / (m + m_a) sqrt(pi/2 f_n Q ASD) /
    omega_n^2. Exact for a constant-parameter oscillator; here the air's mass and damping vary
    with frequency across the half-power band 2 zeta f_n, an O(zeta) relative effect, and the
    band 0.05 - 2000 Hz truncates less than 1e-4: tolerance zeta on the RMS."""
    p = spring_panel(h0)
    modes = coupled_modes(p, 1)
    fn, zeta, ma = modes.frequency_hz[0], modes.damping_ratio[0], modes.added_mass[0]
    asd = AccelerationSpectrum([0.05, 2000.0], [0.01, 0.01])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # k = omega h0 / c0 > 0.1 at the top: far off the peak
        res = random_vibration(p, asd, points=[(0.0, 0.0), (0.3, 0.2)], acceleration=True,
                               tol=1e-3)
    wn = 2 * np.pi * fn
    miles = MASS / (MASS + ma) * math.sqrt(math.pi / (4 * zeta) * fn * 0.01 * G0**2) / wn**2
    z = res.rms["gap 0"]
    print(f"h0 = {h0 * 1e3:g} mm: f_n {fn:.4f} Hz, zeta {zeta:.4%}, m_a {ma:.3f} kg; gap "
          f"closure rms {z[0]:.6e} m, Miles {miles:.6e} m, ratio - 1 = {z[0] / miles - 1:.2e} "
          f"({res.samples} frequencies, {res.batches} batches, {res.seconds:.1f} s)")
    assert res.converged and np.all(res.rms_error["gap 0"] <= 1e-3)
    assert abs(z[0] / miles - 1) < zeta
    assert z[1] == pytest.approx(z[0], rel=1e-3)  # a rigid heave: the same everywhere
    # the four springs carry K/4 times the closure at the corners (the plate hardly bends)
    np.testing.assert_allclose(res.rms["F springs 0"], K_TOTAL / 4 * z[0], rtol=2e-3)
    assert res.gap_widths == {"gap 0": h0}
    np.testing.assert_allclose(res.closure("gap 0"), 3 * z / h0, rtol=1e-14)


def test_transfer_per_unit_acceleration(panel):
    """The PSD the sampling reports at a frequency equals S |(w - 1)/(-omega^2)|^2 from the
    panel's own base-motion response (w absolute per m of base displacement)."""
    asd = AccelerationSpectrum([5.0, 50.0], [0.02, 0.02])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = random_vibration(panel, asd, points=[(0.1, 0.1)], pressure_points=[(0.0, 0.0)],
                               velocity=True, tol=1e-3)
    f = res.frequency_hz[[3, 40, -5]]
    r = panel.harmonic_response(f, BaseMotion(1.0), plate_points=[(0.1, 0.1)],
                                pressure_points=[(0.0, 0.0)], fields=False, method="direct")
    om2 = (2 * np.pi * f) ** 2
    s = 0.02 * G0**2
    idx = [3, 40, -5]
    np.testing.assert_allclose(res.psd["gap 0"][idx, 0], s * np.abs((r.w[0][:, 0] - 1) / om2)**2,
                               rtol=1e-6)
    np.testing.assert_allclose(res.psd["w 0"][idx, 0], s * np.abs(r.w[0][:, 0] / om2) ** 2,
                               rtol=1e-6)
    np.testing.assert_allclose(res.psd["w 0 velocity"][idx, 0],
                               s * np.abs(r.w[0][:, 0]) ** 2 / om2, rtol=1e-6)
    np.testing.assert_allclose(res.psd["p"][idx, 0], s * np.abs(r.p[:, 0] / om2) ** 2,
                               rtol=1e-6)
    assert default_gaps(panel) == {"gap 0": ("w 0", "base")}


def test_reciprocity_against_outer_pressure_loads(panel):
    probes, _ = probe_outputs(panel, [np.array([[0.1, -0.3], [0.05, 0.2]])], [(0.0, 0.0)])
    import scipy.sparse as sp

    C = sp.vstack([probes["w 0"], probes["p"]]).tocsr()
    kappa = np.array([[3.0, -1.0, 0.0], [0.5, 2.0, 0.0]])
    f = 37.0
    y = plane_wave_responses(panel, f, kappa, C)
    for q in range(kappa.shape[1]):
        kx, ky = kappa[:, q]
        r = panel.harmonic_response(
            [f], OuterPressure(p=lambda x, yy, kx=kx, ky=ky: np.exp(-1j * (kx * x + ky * yy))),
            plate_points=[(0.1, 0.05), (-0.3, 0.2)], pressure_points=[(0.0, 0.0)],
            fields=False, method="direct")
        direct = np.concatenate([r.w[0][0], r.p[0]])
        np.testing.assert_allclose(y[:, q], direct, rtol=1e-10, atol=1e-12 * abs(direct).max())


@pytest.mark.parametrize("kr", [0.0, 3.0, 40.0, 150.0])
def test_plane_waves_average_to_sin_kr_over_kr(kr):
    s, w = diffuse_directions(kr)
    assert np.all(w > 0) and w.sum() == pytest.approx(1.0, abs=1e-14)
    r = np.linspace(0.0, kr, 301)  # the distances the rule is made for
    worst = 0.0
    for ang in np.linspace(0.0, np.pi / 2, 5):
        d = s[0] * np.cos(ang) + s[1] * np.sin(ang)
        approx = np.exp(-1j * np.outer(r, d)) @ w
        worst = max(worst, np.abs(approx - np.sinc(r / np.pi)).max())
    print(f"kr_max {kr}: {w.size} directions, max error {worst:.1e}")
    assert worst < 1e-13


def gauss_4d_joint_acceptance(m, n, k, pts=48):
    """(1/A^2) int int phi phi' sin(kr)/(kr): Gauss-Legendre in x and y, kernel directly."""
    x, wx = np.polynomial.legendre.leggauss(pts)
    X, Y = np.meshgrid(LX * x, LY * x, indexing="ij")
    W = np.outer(LX * wx, LY * wx).ravel()
    phi = (np.sin(m * np.pi * (X + LX) / (2 * LX))
           * np.sin(n * np.pi * (Y + LY) / (2 * LY))).ravel()
    X, Y = X.ravel(), Y.ravel()
    total = 0.0
    for a in range(0, X.size, 256):
        r = np.hypot(X[a:a + 256, None] - X[None], Y[a:a + 256, None] - Y[None])
        total += (W[a:a + 256] * phi[a:a + 256]) @ (np.sinc(k * r / np.pi) @ (W * phi))
    return total / AREA**2


@pytest.mark.parametrize("m, n", [(1, 1), (2, 1), (3, 2)])
@pytest.mark.slow
def test_joint_acceptance_of_simply_supported_modes(m, n):
    mesh = rectangle_mesh(LX, LY, 16, 16)
    plate = Plate(mesh, PlateMaterial.isotropic(70e9, 0.3, 1e-3, 2700.0))

    def phi(x, y):
        return np.sin(m * np.pi * (x + LX) / (2 * LX)) * np.sin(n * np.pi * (y + LY) / (2 * LY))

    f = np.array([1.0, 100.0, 300.0, 1000.0])
    got = joint_acceptance(plate, phi, f, c0=340.0)
    ref = [gauss_4d_joint_acceptance(m, n, 2 * np.pi * fi / 340.0) for fi in f]
    print(f"mode ({m}, {n}): j^2 = {np.array2string(got, precision=6)}, 4-D Gauss "
          f"{np.array2string(np.array(ref), precision=6)}")
    np.testing.assert_allclose(got, ref, rtol=1e-7, atol=1e-12)
    if (m, n) == (1, 1):
        assert got[0] == pytest.approx((2 / np.pi) ** 4, rel=1e-4)  # k -> 0: (int phi / A)^2


def test_diffuse_field_tends_to_the_fully_correlated_one(panel):
    """At low frequency every point of the face moves in phase: 1 - S_diffuse / S_normal
    vanishes like (k L)^2."""
    pts = [np.array([[0.0, 0.3], [0.0, 0.1]])]
    diffuse = acoustic_transfer(panel, pts, [(0.0, 0.0)], field="diffuse")
    normal = acoustic_transfer(panel, pts, [(0.0, 0.0)], field="normal")
    f = np.array([2.0, 4.0, 8.0, 16.0])
    d, n = diffuse(f), normal(f)
    gaps = []
    for key in ("w 0", "p"):
        ratio = (np.abs(d[key]) ** 2).sum(axis=2) / (np.abs(n[key]) ** 2).sum(axis=2)
        gaps.append(1 - ratio)
    gaps = np.concatenate(gaps, axis=1)
    slope = np.polyfit(np.log(f), np.log(np.abs(gaps)), 1)[0]
    print("1 - S_diffuse/S_normal at the centre:", gaps[:, 0], "log-log slopes", slope)
    assert np.all(np.abs(gaps[0]) < 1e-3)
    assert 1.95 < slope[0] < 2.05 and np.all(slope > 1.95)  # at least quadratic everywhere


@pytest.mark.slow
def test_acoustic_rms_against_a_uniform_grid(panel):
    """One 500 Hz band at normal incidence, far above the heave mode: the RMS equals the
    trapezoid integral of S |H|^2 on 1001 frequencies of the panel's harmonic response."""
    spl = BandSpectrum([400, 500, 630], [110.0, 130.0, 110.0])
    band = (spl.lower_hz[1], spl.upper_hz[1])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = acoustic_response(panel, spl, points=[(0.2, 0.1)], field="normal", band=band,
                                tol=1e-6)
        f = np.linspace(*band, 1001)
        r = panel.harmonic_response(f, OuterPressure(1.0), plate_points=[(0.2, 0.1)],
                                    fields=False, tol=1e-10)
    ms = np.trapezoid(spl.levels_psd[1] * np.abs(r.w[0][:, 0]) ** 2, f)
    print(f"500 Hz band: rms {res.rms['w 0'][0]:.8e} m, uniform grid {math.sqrt(ms):.8e} m")
    assert res.rms["w 0"][0] == pytest.approx(math.sqrt(ms), rel=1e-6)
    assert res.rms["gap 0"][0] == pytest.approx(res.rms["w 0"][0], rel=1e-14)


def test_bad_panel_input(panel):
    with pytest.raises(TypeError, match="asd must be an AccelerationSpectrum"):
        random_vibration(panel, [1.0], points=[(0.0, 0.0)])
    with pytest.raises(TypeError, match="spl must be a BandSpectrum"):
        acoustic_response(panel, AccelerationSpectrum([1, 2], [1, 1]), points=[(0.0, 0.0)])
    with pytest.raises(ValueError, match="field must be one of"):
        acoustic_transfer(panel, [None], [(0.0, 0.0)], field="grazing")
    with pytest.raises(ValueError, match=r"plate must be an index in \[0, 0\]"):
        acoustic_transfer(panel, [None], [(0.0, 0.0)], plate=1)
    with pytest.raises(ValueError, match="kr_max must be a finite number >= 0"):
        diffuse_directions(-1.0)
    with pytest.raises(ValueError, match="points"):
        random_vibration(panel, AccelerationSpectrum([1, 2], [1, 1]), points=[(5.0, 0.0)])



def _three_panel_stack(lx: float, ly: float, stiffness):
    """Three 2 mm aluminium panels (4 x 4 cells) over a wall, 5 mm gaps, hold-downs at the
    corners (rigid for ``stiffness`` None, else springs, N/m), loss factor 0.02."""
    from skfem_narrowgap.coupled.stack import HoldDowns, PanelStack

    mesh = rectangle_mesh(lx, ly, 4, 4)
    corners = [(-lx, -ly), (lx, -ly), (lx, ly), (-lx, ly)]
    mat = PlateMaterial.isotropic(70e9, 0.3, 2e-3, 2700.0)
    stack = PanelStack([Plate(mesh, mat) for _ in range(3)], None,
                       [GapFE(mesh, h0=5e-3) for _ in range(3)],
                       hold_downs=HoldDowns(corners, stiffness), loss_factor=0.02)
    return stack, corners


def test_a_stack_with_spring_hold_downs():
    """Three panels on a wall joined by spring hold-downs at the corners: the gaps follow the
    stack (gap j between plate j - 1, or the wall, and plate j), and the hold-down spring
    forces of the stack (its own output rows, the hysteretic spring force (1 + i eta) k dw)
    are |1 + i eta| k times the gap closures at the corners that the launch layer forms from
    the plates' displacements."""
    k = 2e5
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        stack, corners = _three_panel_stack(0.4, 0.3, k)
        assert default_gaps(stack) == {"gap 0": ("w 0", "base"), "gap 1": ("w 1", "w 0"),
                                       "gap 2": ("w 2", "w 1")}
        asd = AccelerationSpectrum([5.0, 200.0], [0.01, 0.01])
        res = random_vibration(stack, asd, points=corners, tol=3e-3)
    print(res)
    assert res.gap_widths == {"gap 0": 5e-3, "gap 1": 5e-3, "gap 2": 5e-3}
    for gap, spring in (("gap 0", "F hold-down base-0"), ("gap 1", "F hold-down 0-1"),
                        ("gap 2", "F hold-down 1-2")):
        np.testing.assert_allclose(res.rms[spring], abs(1 + 0.02j) * k * res.rms[gap],
                                   rtol=1e-8)
    assert res.converged


@pytest.mark.slow
def test_the_default_reduced_tolerance_against_direct_solves():
    """The stack under GEVS-like base motion with the default rom_tol (tol / 1000) and with
    every frequency solved directly: every RMS (the plates, the gap closures, the hold-down
    reactions) agrees to tol / 10."""
    tol = 1e-2
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        stack, _ = _three_panel_stack(0.4, 0.3, None)
        asd = AccelerationSpectrum([20.0, 50.0, 800.0, 2000.0], [0.013, 0.08, 0.08, 0.013])
        rom = random_vibration(stack, asd, points=[(0.1, 0.05)], tol=tol)
        direct = random_vibration(stack, asd, points=[(0.1, 0.05)], tol=tol, method="direct")
    assert rom.rms.keys() == direct.rms.keys() and rom.samples == direct.samples
    for name, value in direct.rms.items():
        np.testing.assert_allclose(rom.rms[name], value, rtol=tol / 10, err_msg=name)


def test_acoustic_transfer_of_a_stack_against_outer_pressure():
    """Normal incidence on the outermost panel of a three-panel stack: every plate's w and
    the pressures of two gaps equal the public harmonic response to OuterPressure(plate=2)."""
    from skfem_narrowgap.launch.vibration import plate_point_sets

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        stack, _ = _three_panel_stack(0.8375, 0.625, None)
    gap_points = [[(0.1, 0.1)], None, [(0.2, 0.0)]]
    transfer = acoustic_transfer(stack, plate_point_sets(stack, [(0.3, 0.2)]), gap_points,
                                 plate=2, field="normal")
    f = np.array([7.0, 50.0])
    y = transfer(f)
    r = stack.harmonic_response(f, OuterPressure(1.0, plate=2), plate_points=[[(0.3, 0.2)]] * 3,
                                pressure_points=gap_points, fields=False, method="direct")
    for i in range(3):
        np.testing.assert_allclose(y[f"w {i}"][:, :, 0], r.w[i], rtol=1e-9)
    np.testing.assert_allclose(y["p"][:, :, 0], r.p, rtol=1e-9)


def test_a_gap_between_different_points_is_refused():
    """A gap closure is the difference of two plates' w at one (x, y): default gaps between
    plates given different points are left out, explicit ones refused."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        stack, _ = _three_panel_stack(0.4, 0.3, 1e5)
        asd = AccelerationSpectrum([5.0, 50.0], [0.01, 0.01])
        pts = [[(0.0, 0.0)], [(0.1, 0.1)], [(0.1, 0.1)]]
        res = random_vibration(stack, asd, points=pts, tol=1e-2)
        assert "gap 1" not in res.names and "gap 2" in res.names
        with pytest.raises(ValueError, match=r"gaps\['gap 1'\] = \('w 1', 'w 0'\) relates "
                                             "displacements at different points"):
            random_vibration(stack, asd, points=pts, gaps={"gap 1": ("w 1", "w 0")})
