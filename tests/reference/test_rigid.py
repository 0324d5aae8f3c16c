"""Rigid-panel dynamics against exact single-degree-of-freedom results, and its readable
response (RigidPanelResponse: the repr table, to_csv, to_dict)."""

import json
import math

import numpy as np
import pytest

from skfem_narrowgap import PAPER_AIR, translating_panel_force
from skfem_narrowgap.reference.rigid import RigidPanel, RigidPanelResponse

M, K = 2.5, 9424.0
WN = math.sqrt(K / M)


@pytest.mark.parametrize("xi", [0.001, 0.05, 0.44, 0.9, 0.99])
def test_viscous_damper_exact(xi):
    """Z = -i omega c: roots omega = wn (sqrt(1 - xi^2) + i xi) exactly; phase resonance at wn;
    amplitude resonance at wn sqrt(1 - 2 xi^2) when xi < 1/sqrt(2), none above."""
    c = 2 * xi * M * WN
    r = RigidPanel(M, K, lambda w: -1j * w * c).response()
    assert r.omega_eig == pytest.approx(WN * complex(math.sqrt(1 - xi**2), xi), rel=1e-10)
    assert r.xi_eig == pytest.approx(xi, rel=1e-10)
    assert r.f_eig_hz == pytest.approx(WN / (2 * math.pi), rel=1e-10)
    assert r.f_phase_hz == pytest.approx(WN / (2 * math.pi), rel=1e-12)
    assert r.xi_phase == pytest.approx(xi, rel=1e-12)
    assert r.added_mass == pytest.approx(0.0, abs=1e-9)
    if xi < 1 / math.sqrt(2):
        assert r.f_amplitude_hz == pytest.approx(WN * math.sqrt(1 - 2 * xi**2) / (2 * math.pi),
                                                 rel=1e-6)
    else:
        assert r.f_amplitude_hz is None


def test_added_mass_and_frequency_dependent_load():
    """Z = omega^2 ma + a spring ka: phase resonance sqrt((K - ka)/(M + ma))."""
    ma, ka = 20.0, -300.0
    p = RigidPanel(M, K, lambda w: w**2 * ma + ka)
    r = p.response()
    wp = math.sqrt((K - ka) / (M + ma))
    assert r.f_phase_hz * 2 * math.pi == pytest.approx(wp, rel=1e-12)
    assert abs(r.omega_eig) == pytest.approx(wp, rel=1e-10)
    assert p.added_mass(3.0) == pytest.approx(ma + ka / 9.0)


def test_branch_followed_for_a_gap_with_its_own_resonance():
    """A load with a resonance of its own (a damped absorber mass m2 on a spring k2 and damper
    c2) gives a quartic characteristic polynomial with two root pairs: the continuation must
    land on one of its roots."""
    m2, k2, c2 = 1.0, 4000.0, 30.0

    def z_abs(w):  # force of the absorber on the panel per unit panel displacement
        s = k2 + 1j * w * c2
        return s * w**2 * m2 / (s - w**2 * m2)

    r = RigidPanel(M, K, z_abs).response()
    # characteristic: (K - w^2 M)(s - w^2 m2) - s w^2 m2 = 0 -> quartic in w
    w = np.polynomial.Polynomial([0, 1])
    s = k2 + 1j * w * c2
    poly = (K - w**2 * M) * (s - w**2 * m2) - s * w**2 * m2
    roots = poly.roots()
    assert np.min(np.abs(roots - r.omega_eig)) < 1e-8 * abs(r.omega_eig)


def test_receptance_is_inverse_dynamic_stiffness():
    p = RigidPanel(M, K, lambda w: -1j * w * 10.0)
    w = np.array([10.0, 61.0, 100.0])
    assert np.allclose(p.receptance(w), 1 / (K - w**2 * M + 1j * w * 10.0), rtol=1e-14)


@pytest.mark.parametrize("mass, stiffness, name", [(0.0, 1.0, "mass"), (1.0, -1.0, "stiffness"),
                                                   (np.nan, 1.0, "mass")])
def test_bad_input(mass, stiffness, name):
    with pytest.raises(ValueError, match=name):
        RigidPanel(mass, stiffness, lambda w: 0.0)


def test_from_vacuum_frequency():
    p = RigidPanel.from_vacuum_frequency(1.53, 2.96, lambda w: 0.0)
    assert p.omega_vacuum == pytest.approx(2 * math.pi * 2.96)
    with pytest.raises(ValueError, match="f_vacuum_hz"):
        RigidPanel.from_vacuum_frequency(1.53, 0.0, lambda w: 0.0)


@pytest.mark.parametrize("xi", [0.05, 0.9, 1.5])
def test_phase_and_eigenvalue_of_a_viscous_damper(xi):
    """Z = -i omega c: phase resonance wn, xi_phase = xi, root wn (sqrt(1 - xi^2) + i xi)
    (None above critical damping); the numbers response() reports, bit for bit."""
    c = 2 * xi * M * WN
    wp, xi_p, we = RigidPanel(M, K, lambda w: -1j * w * c).phase_and_eigenvalue()
    assert wp == pytest.approx(WN, rel=1e-12) and xi_p == pytest.approx(xi, rel=1e-12)
    if xi < 1:
        assert we == pytest.approx(WN * complex(math.sqrt(1 - xi**2), xi), rel=1e-10)
    else:
        assert we is None
    r = RigidPanel(M, K, lambda w: -1j * w * c).response()
    assert (r.f_phase_hz, r.xi_phase, r.omega_eig) == (wp / (2 * math.pi), xi_p, we)


def test_overdamped_mode_is_reported_not_hidden():
    c = 2 * 1.5 * M * WN  # xi = 1.5: both roots on the imaginary axis
    with pytest.raises(RuntimeError, match="critical damping"):
        RigidPanel(M, K, lambda w: -1j * w * c).eigenfrequency()


# ------------------------------------------------------------------ RigidPanelResponse
def test_rigid_response_critically_damped():
    r = RigidPanelResponse(f_vacuum_hz=10.0, f_phase_hz=4.0, xi_phase=1.2, f_eig_hz=None,
                           f_damped_hz=None, xi_eig=None, f_amplitude_hz=None,
                           added_mass=15.25, omega_eig=None)
    text = repr(r)
    assert text.splitlines()[0] == "RigidPanelResponse"
    values = {ln[:30].strip(): ln[30:].split()[0] for ln in text.splitlines()[2:]}
    assert float(values["vacuum frequency"]) == 10.0
    assert float(values["damping at phase resonance"]) == pytest.approx(120.0)
    assert values["damped eigenfrequency"] == "-"
    assert float(values["added mass"]) == 15.25
    assert text.splitlines()[-1].split()[-1] == "kg"
    d = r.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["f_eig_hz"] is None and d["omega_eig_re_rad_s"] is None
    assert d["xi_phase"] == 1.2 and d["added_mass"] == 15.25


def test_rigid_response_real(tmp_path, read_csv):
    m, k, h0, lx = 2.516, 8 * 1178.0, 3e-3, 0.49

    def load(omega):
        return translating_panel_force(omega, h0, lx, lx, PAPER_AIR, model="viscothermal")

    r = RigidPanel(mass=m, stiffness=k, gap_load=load).response()
    header, data = read_csv(r.to_csv(tmp_path / "r.csv"))
    assert data.shape == (1, 10)
    col = dict(zip(header, data[0], strict=True))
    assert col["f_vacuum_hz"] == pytest.approx(math.sqrt(k / m) / (2 * math.pi), rel=1e-12)
    # phase resonance: K = (m + m_a) omega_p^2
    assert col["added_mass"] == pytest.approx(k / (2 * math.pi * col["f_phase_hz"]) ** 2 - m,
                                              rel=1e-12)
    we = complex(col["omega_eig_re_rad_s"], col["omega_eig_im_rad_s"])
    assert abs(we) / (2 * math.pi) == pytest.approx(col["f_eig_hz"], rel=1e-12)
    assert we.imag / abs(we) == pytest.approx(col["xi_eig"], rel=1e-12)
    line = next(ln for ln in repr(r).splitlines() if "vacuum frequency" in ln)
    assert float(line.split()[2]) == pytest.approx(math.sqrt(k / m) / (2 * math.pi), rel=1e-5)
    assert json.loads(json.dumps(r.to_dict(), allow_nan=False))["f_phase_hz"] == \
        col["f_phase_hz"]


def test_the_added_mass_has_the_unit_of_the_motion():
    """kg for a translating panel (the default), kg m^2 for a rotating one; never both."""
    heave = RigidPanel(M, K, lambda w: w**2 * 0.5).response()
    rotation = RigidPanel(M, K, lambda w: w**2 * 0.5, motion="rotation").response()
    assert rotation.motion == "rotation" and heave.motion == "translation"
    assert repr(heave).splitlines()[-1].split() == ["added", "mass", "0.5", "kg"]
    assert repr(rotation).splitlines()[-1].split() == ["added", "inertia", "0.5", "kg", "m^2"]
    assert "kg (kg m^2)" not in repr(heave) + repr(rotation)
    again = RigidPanel.from_vacuum_frequency(M, 3.0, lambda w: 0.0, motion="rotation")
    assert again.response().motion == "rotation"
    assert heave.to_dict().keys() == rotation.to_dict().keys()  # the same columns
    with pytest.raises(ValueError, match=r"^motion must be one of \['translation', "
                                         r"'rotation'\], got 'heave'"):
        RigidPanel(M, K, lambda w: 0.0, motion="heave")


def test_a_load_that_takes_no_arrays_gives_the_same_roots():
    """The root searches offer the gap load an array of frequencies (one call for the
    Newton step's two values); a load written for scalars only (cmath) is called once per
    frequency instead, with the same exact root of the damped oscillator."""
    import cmath

    c = 0.3 * 2 * math.sqrt(K * M)
    calls = []

    def scalar_only(w):
        calls.append(w)
        return complex(cmath.exp(0) * -1j * w * c)  # complex() refuses an array

    r = RigidPanel(M, K, scalar_only).response()
    xi = c / (2 * math.sqrt(K * M))
    assert r.omega_eig == pytest.approx(WN * complex(math.sqrt(1 - xi**2), xi), rel=1e-10)
    assert all(np.ndim(w) == 0 for w in calls[2:])  # after the first refusals, scalars only
