"""Tables I and II with the air outside the gap (skfem_narrowgap.paper.outer_air).

The radiation reduced to the rigid modes against independent values: the rigid square
piston's low-frequency radiation mass ``0.473201 rho s^3`` and its exact impedance at small
k s (the difference-variable integral of tests/fe/test_baffled.py); the free (unbaffled)
square's added-mass coefficient against DNV's table (0.579, DNVGL-RP-N103 Table A-2, see
tests/fe/test_unbaffled.py); the six-way rows against each other: each outer face
lowers the frequency by its mass's share, the corrections' masses add, and the coarser
end-correction gap against a finer one; the continuum end correction against the Stokes flow
through a slit (Hasimoto's 8/(3 pi)).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import dblquad

from skfem_narrowgap import PAPER_AIR
from skfem_narrowgap._checks import ModelValidityWarning
from skfem_narrowgap.paper.data import ROTATING_PANEL, TABLE_I, TABLE_II, TRANSLATING_PANEL
from skfem_narrowgap.paper.experiments import fe_gap_load_factory, table1, table2
from skfem_narrowgap.paper.outer_air import (
    MODELS,
    outer_air_study,
    panel_free_radiation,
    panel_radiation,
)
from skfem_narrowgap.physics.narrow_gap import Model
from skfem_narrowgap.reference.rigid import RigidPanel

RHO, C = PAPER_AIR.density, PAPER_AIR.speed_of_sound
#: int int dA dA / |x - y| over the unit square (closed form, tests/fe/test_baffled.py)
SQUARE_STATIC = 4 * math.log(1 + math.sqrt(2)) - 4 * (math.sqrt(2) - 1) / 3
SIDE = 2 * TRANSLATING_PANEL.lx  # the translating panel is a square, 0.98 m


@pytest.fixture(scope="module")
def heave():
    return panel_radiation("translating")


@pytest.fixture(scope="module")
def rotation():
    return panel_radiation("rotating")


@pytest.fixture(scope="module")
def study():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        paper = {"table1": table1(), "table2": table2()}
    return outer_air_study(paper)


@pytest.mark.slow
def test_square_piston_radiation_mass(heave):
    """0.473201 rho s^3 = 0.53445 kg for the 0.98 m square: 2 x 2 BFS 4.0e-4, 4 x 4 8.3e-5."""
    exact = RHO * SQUARE_STATIC / (2 * math.pi) * SIDE**3
    assert SQUARE_STATIC / (2 * math.pi) == pytest.approx(0.473201, abs=1e-6)
    assert heave.mass == pytest.approx(exact, rel=5e-4)
    assert panel_radiation("translating", n_elements=4).mass == pytest.approx(exact, rel=1e-4)


def test_square_piston_impedance_at_small_ka(heave):
    """The series load against the exact square piston at the highest frequency of Table I
    (k s = 0.14) and at 4 times it (k s = 0.55): within the mesh's 4e-4."""
    for f in (TABLE_I[0][1], 4 * TABLE_I[0][1]):
        omega = 2 * math.pi * f
        ks = omega / C * SIDE
        parts = [dblquad(lambda v, u, g=g, ks=ks: (1 - u) * (1 - v) * g(ks * math.hypot(u, v))
                         / math.hypot(u, v), 0, 1, 0, 1, epsabs=1e-13, epsrel=1e-11)[0]
                 for g in (lambda x: math.cos(x) - 1, lambda x: -math.sin(x))]
        impedance = (1j * omega * RHO / (2 * math.pi) * SIDE**3
                     * (SQUARE_STATIC + 4 * (parts[0] + 1j * parts[1])))  # N s/m
        exact = -1j * omega * impedance  # -D = -i omega Z, N/m
        assert heave.load(omega) == pytest.approx(exact, rel=5e-4)
        # the radiation resistance (Im of the load, -omega R) to the mesh's accuracy too
        assert heave.load(omega).imag == pytest.approx(exact.imag, rel=5e-4)


def test_rigid_modes_and_the_rotation(heave, rotation):
    """r = 1 and r = x are the rigid modes (int r^2 dA exact); the rotation's monopole term
    vanishes (int x dA = 0) and its inertia converges (2 x 2 against 4 x 4: 1.8e-3)."""
    e = ROTATING_PANEL
    A = rotation.radiation.values
    assert np.sum(A.x[0] ** 2 * A.dx) == pytest.approx((2 * e.lx) ** 3 * 2 * e.ly / 12,
                                                          rel=1e-12)
    # the plate's own interpolation of the DOF vector reproduces w = x
    assert np.allclose(np.asarray(A.dof_basis.interpolate(rotation.mode))[:, 0],
                       np.asarray(A.dof_basis.global_coordinates())[0][:, 0], atol=1e-12)
    assert abs(rotation.reduced[1]) < 1e-12 * rotation.reduced[0] * e.lx**2
    assert abs(heave.reduced[1]) == pytest.approx(SIDE**4, rel=1e-12)  # (int dA)^2
    fine = panel_radiation("rotating", n_elements=4)
    assert rotation.mass == pytest.approx(fine.mass, rel=2.5e-3)


@pytest.mark.parametrize("kind", ["translating", "rotating"])
def test_series_at_complex_omega(kind, heave, rotation):
    """At a damped eigenfrequency (xi = 30 %) the polynomial equals the full matrix."""
    rad = heave if kind == "translating" else rotation
    omega = 2 * math.pi * 3.6 * complex(math.sqrt(1 - 0.09), 0.3)
    assert rad.load(omega) == pytest.approx(rad.direct_load(omega), rel=1e-9)
    assert rad.truncation_bound(omega) < 1e-9


@pytest.mark.slow
def test_rows_beside_the_measurements(study):
    assert [r["h0_mm"] for r in study["table1"]] == [float(h) for h, _, _ in TABLE_I]
    assert [r["h0_mm"] for r in study["table2"]] == [float(h) for h, _, _ in TABLE_II]
    for key in ("table1", "table2"):
        for r in study[key]:
            for m in MODELS:
                assert r[f"f_{m}_diff_pct"] == pytest.approx(
                    100 * (r[f"f_{m}_hz"] / r["f_measured_hz"] - 1))
    # the paper's model at 50 mm: 8.50 Hz against the measured 7.57 Hz
    t1 = {r["h0_mm"]: r for r in study["table1"]}
    assert t1[50.0]["f_paper_diff_pct"] == pytest.approx(100 * (8.497 / 7.574 - 1), abs=0.05)
    # what the report's sentence says: the outer air closes the difference where the gap is
    # wide (within 2 %), not where it is narrow (still above 5 %)
    assert abs(t1[50.0]["f_both_diff_pct"]) < 2.0
    assert t1[3.0]["f_both_diff_pct"] > 5.0
    assert study["radiation"]["translating"]["series_error"] < 1e-9


@pytest.mark.parametrize("key, kind", [("table1", "translating"), ("table2", "rotating")])
@pytest.mark.parametrize("face", ["radiation", "radiation_unbaffled"])
def test_radiation_lowers_the_frequency_by_its_mass_share(study, key, kind, face):
    """f_b / f_a = sqrt((m + m_a) / (m + m_a + m_rad)) with m + m_a = K / omega_a^2: to
    4.7e-4 (the gap's added mass is taken at f_a, not at the lower f_b; its change over the
    shift is what is left), for the baffled and the unbaffled face."""
    e = TRANSLATING_PANEL if kind == "translating" else ROTATING_PANEL
    m_rad = study[face][kind]["radiation_mass"]
    for r in study[key]:
        total = e.stiffness / (2 * math.pi * r["f_paper_hz"]) ** 2
        assert r[f"f_{face}_hz"] / r["f_paper_hz"] == pytest.approx(
            math.sqrt(total / (total + m_rad)), rel=1e-3)


@pytest.mark.parametrize("key, kind", [("table1", "translating"), ("table2", "rotating")])
@pytest.mark.parametrize("both, face", [("both", "radiation"),
                                        ("both_unbaffled", "radiation_unbaffled")])
def test_the_two_corrections_add_their_masses(study, key, kind, both, face):
    """K / omega^2 of "both" ("both_unbaffled") minus the paper's is the sum of the two
    corrections' (to 3.3e-4), and each correction lowers the frequency; the end correction
    adds damping at every gap."""
    e = TRANSLATING_PANEL if kind == "translating" else ROTATING_PANEL

    def total(f):
        return e.stiffness / (2 * math.pi * f) ** 2

    for r in study[key]:
        a = total(r["f_paper_hz"])
        added = total(r[f"f_{both}_hz"]) - a
        parts = (total(r[f"f_{face}_hz"]) - a) + (total(r["f_end_correction_hz"]) - a)
        assert added == pytest.approx(parts, rel=1e-3)
        assert r[f"f_{both}_hz"] < min(r[f"f_{face}_hz"], r["f_end_correction_hz"])
        assert r["f_end_correction_hz"] < r["f_paper_hz"]
        assert r["xi_end_correction_pct"] > r["xi_paper_pct"]
        assert r["dl_mm"] == pytest.approx(0.8488 * r["h0_mm"], rel=3e-3)


def test_end_correction_gap_converged():
    """The 8 x 8 Q2 gap with the end correction against 16 x 16: phase resonance to 2.4e-5
    at 3 mm and 3e-6 at 50 mm; without the correction it agrees with the series (the
    reproduction's own FE check), so the end-correction column is the correction's."""
    coarse = fe_gap_load_factory("translating", 8, "Q2", end_correction=True)
    fine = fe_gap_load_factory("translating", 16, "Q2", end_correction=True)
    e = TRANSLATING_PANEL
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        for h0 in (3e-3, 50e-3):
            f = [RigidPanel(e.mass, e.stiffness, g(h0, Model.VISCOTHERMAL)).phase_resonance()
                 for g in (coarse, fine)]
            assert f[0] == pytest.approx(f[1], rel=5e-5)


def test_free_square_panel_against_the_dnv_coefficient(study):
    """The translating panel's free plate (both faces): C_A = M / (rho pi s^3 / 4) against
    DNV's 0.579 for a square, 0.57969 (the table's rounding, 9e-4, and the extrapolation's
    error); the outer face carries half, less than the baffled face (Thomson's principle)."""
    free = study["radiation_unbaffled"]["translating"]
    assert free["added_mass_coefficient"] == pytest.approx(0.579, rel=1.5e-3)
    assert free["free_plate_mass"] == pytest.approx(
        0.579 * RHO * math.pi * SIDE**3 / 4, rel=1.5e-3)
    assert free["radiation_mass"] == pytest.approx(free["free_plate_mass"] / 2, rel=1e-12)
    assert free["radiation_mass"] < study["radiation"]["translating"]["radiation_mass"]
    assert free["extrapolation_change"] < 1e-2  # 7.3e-3


@pytest.mark.slow
def test_free_rotating_panel_converges():
    """The rotating panel's free inertia (kg m^2, both faces), extrapolated from 12 and 16
    cells (the default): 0.22714, from 16 and 24: 0.22700, from 24 and 32 (not run, 7 s):
    0.22692; the default within 6.1e-4 of the next pair, while the 16-cell value alone is
    1.4e-2 low."""
    default = panel_free_radiation("rotating")
    fine = panel_free_radiation("rotating", n_elements=(16, 24))
    assert default.free_mass == pytest.approx(fine.free_mass, rel=1e-3)
    assert fine.extrapolation_change < default.extrapolation_change < 2e-2


@pytest.mark.parametrize("kind", ["translating", "rotating"])
def test_free_face_damping_is_the_dipoles(study, kind):
    """The unbaffled face's resistance at the highest measured frequency over the baffled
    face's: (k l)^2 smaller in heave (3.3e-4), (k l)^4 in rotation (1.6e-5), so the free
    face lowers the damping ratio (its mass) where the baffled one raises it (50 mm)."""
    ratio = study["radiation_unbaffled"][kind]["resistance_ratio"]
    assert ratio < (1e-3 if kind == "translating" else 1e-4)
    key = "table1" if kind == "translating" else "table2"
    wide = {r["h0_mm"]: r for r in study[key]}[50.0]
    assert wide["xi_radiation_unbaffled_pct"] < wide["xi_paper_pct"]
    if kind == "translating":
        assert wide["xi_radiation_pct"] > wide["xi_paper_pct"]


def test_free_face_load_polynomial():
    """omega^2 M/2 - i omega R/2 with R = omega^4 M^2 / (12 pi rho c^3) (heave): the terms
    against the formula written out, at a complex eigenfrequency too."""
    free = panel_free_radiation("translating", n_elements=(6, 8))
    M = free.free_mass
    for omega in (2 * math.pi * 7.5, 2 * math.pi * 3.6 * complex(math.sqrt(0.91), 0.3)):
        expected = omega**2 * M / 2 - 1j * omega * omega**4 * M**2 / (
            12 * math.pi * RHO * C**3) / 2
        assert free.load(omega) == pytest.approx(expected, rel=1e-12)
    with pytest.raises(ValueError, match="n_elements must be two cell counts"):
        panel_free_radiation("translating", n_elements=(8, 8))


# ---------------------------------------------------------------------- the open edges
def _graded(breaks, lo, hi, hmin, hmax, grow=1.4):
    """Nodes on [lo, hi]: size hmin at each break point (and not at lo, hi), growing
    geometrically by ``grow`` up to hmax away from them."""
    def ramp(length):  # distances from a break, sizes hmin, hmin grow, ... up to hmax
        s, h, out = 0.0, hmin, [0.0]
        while s + h < length:
            s += h
            out.append(s)
            h = min(h * grow, hmax)
        return np.array(out)

    nodes = [np.array([lo, hi]), np.asarray(breaks, float)]
    pts = [lo, *sorted(breaks), hi]
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        graded_a, graded_b = a in breaks, b in breaks
        if graded_a and graded_b:
            r = ramp(0.5 * (b - a))
            nodes += [a + r, b - r]
        elif graded_a:
            nodes.append(a + ramp(b - a))
        elif graded_b:
            nodes.append(b - ramp(b - a))
    x = np.unique(np.concatenate(nodes))
    return x[np.concatenate([[True], np.diff(x) > 0.3 * hmin])]


def _slit_elongation(t, hmin=0.02, radius=15.0):
    """2-D Stokes flow (mu = 1) through a channel of width h = 1 and length t (a slit in a
    wall of thickness t) between two reservoirs (boxes of half size ``radius``), driven by a
    unit pressure difference (traction -p0 n on the boxes' outer sides, no slip elsewhere);
    Taylor-Hood Q2/Q1 on a tensor mesh graded at the corners. Returns the equivalent
    elongation R h^3 / 12 - t of the two exits together (R = dp / Q, Q = a(u, u) / dp)."""
    from skfem import (
        Basis,
        BilinearForm,
        ElementQuad1,
        ElementQuad2,
        ElementVector,
        FacetBasis,
        LinearForm,
        MeshQuad,
        asm,
        bmat,
        condense,
        solve,
    )
    from skfem.helpers import ddot, div, dot, grad

    x = _graded([-t / 2, t / 2], -radius, radius, min(hmin, t / 4), 2.0)
    y = _graded([0.0, 1.0], -radius, radius + 1, hmin, 2.0)
    m = MeshQuad.init_tensor(x, y)
    c = m.p[:, m.t].mean(axis=1)
    m = m.remove_elements(np.nonzero((np.abs(c[0]) < t / 2) & ((c[1] < 0) | (c[1] > 1)))[0])
    bnd = m.boundary_facets()
    mid = m.p[:, m.facets[:, bnd]].mean(axis=1)
    outer = (np.isclose(np.abs(mid[0]), radius) | np.isclose(mid[1], -radius)
             | np.isclose(mid[1], radius + 1))
    u_basis = Basis(m, ElementVector(ElementQuad2()), intorder=4)
    p_basis = u_basis.with_element(ElementQuad1())
    # the gradient form: its natural condition du/dn - p n = -p0 n holds exactly for a
    # developed channel flow, and far out in a reservoir both forms agree
    A = asm(BilinearForm(lambda u, v, w: ddot(grad(u), grad(v))), u_basis)
    B = asm(BilinearForm(lambda u, q, w: -div(u) * q), u_basis, p_basis)
    inlet = FacetBasis(m, u_basis.elem, facets=bnd[outer & (mid[0] < 0)], intorder=4)
    f = asm(LinearForm(lambda v, w: -dot(w.n, v)), inlet)  # p0 = 1 left, 0 right
    K = bmat([[A, B.T], [B, None]], "csr")
    F = np.concatenate([f, np.zeros(p_basis.N)])
    walls = u_basis.get_dofs(facets=bnd[~outer]).all()
    u = solve(*condense(K, F, D=walls))[:u_basis.N]
    flux = u @ (A @ u)  # a(u, u) = dp Q with dp = 1
    return 1.0 / flux / 12.0 - t


@pytest.mark.slow
def test_continuum_end_correction_is_the_slits():
    """Veijola's (and Elmer's ReynoldsSolver's) continuum elongation 0.8488 h is 8/(3 pi) h,
    the equivalent length of a slit in a wall of zero thickness, both exits together
    (Hasimoto's Stokes flow through a slit, Q = pi a^2 dp / (8 mu), a = h/2). The Stokes
    solution here: walls of 0.01 h and 0.005 h, 0.84644 and 0.84706, extrapolated linearly to
    zero thickness 0.84767 (1.4e-3 below 8/(3 pi); with hmin = 0.01 h, growth 1.25 and
    30 h boxes: 0.84845, 4e-4). A wall 2 h thick, the two flanged exits of a channel:
    0.8286 (a 4 h channel on the finer mesh: 0.8309), 0.414 per exit, half the value the
    Robin condition takes for one edge (docs/theory.rst, "Open-edge end correction")."""
    from skfem_narrowgap.fe.gap.edges import edge_elongation

    thin = [_slit_elongation(t) for t in (0.01, 0.005)]
    slit = 2 * thin[1] - thin[0]
    assert slit == pytest.approx(8 / (3 * math.pi), rel=2e-3)
    dl = edge_elongation(1.0)  # m, for h0 = 1 m: Kn = 7e-8, the continuum limit
    assert dl == pytest.approx(8 / (3 * math.pi), rel=1e-4)
    assert slit == pytest.approx(dl, rel=2e-3)
    per_exit = _slit_elongation(2.0) / 2
    assert 0.40 < per_exit < 0.43 and per_exit / dl < 0.5


def test_inviscid_flanged_exit_against_the_conformal_map():
    """Potential flow from a channel of width h = 1 into a half plane (flanged exit): the
    Schwarz-Christoffel map dz/dzeta = -(i h/pi) sqrt(zeta^2 - 1)/zeta with the source
    W = (Q/pi) ln(zeta) gives phi = U x + (Q/pi)(ln 2 - 1) in the channel and
    (Q/pi) ln(pi r/h) far out, so with phi = (Q/pi) ln r held on a far boundary the channel
    carries phi = U x + (Q/pi)(ln(2h/pi) - 1): the end correction to radius r is
    (h/pi)(ln(pi r/(2h)) + 1). Q2 elements, boundary 1000 h away: -0.46198 against -0.46205
    (1.6e-4; the far field's dipole term is O(h/r))."""
    from skfem import (
        Basis,
        BilinearForm,
        ElementQuad2,
        FacetBasis,
        LinearForm,
        MeshQuad,
        asm,
        condense,
        solve,
    )
    from skfem.helpers import dot, grad

    length, far = 3.0, 1000.0
    x = _graded([0.0], -length, far, 0.01, far / 10, grow=1.3)
    x = np.unique(np.concatenate([x, np.linspace(-length, 0, 31)]))
    y = _graded([-0.5, 0.5], -far, far, 0.01, far / 10, grow=1.3)
    m = MeshQuad.init_tensor(x, y)
    c = m.p[:, m.t].mean(axis=1)
    m = m.remove_elements(np.nonzero((c[0] < 0) & (np.abs(c[1]) > 0.5))[0])
    basis = Basis(m, ElementQuad2(), intorder=4)
    A = asm(BilinearForm(lambda u, v, w: dot(grad(u), grad(v))), basis)
    bnd = m.boundary_facets()
    mid = m.p[:, m.facets[:, bnd]].mean(axis=1)
    inlet = FacetBasis(m, ElementQuad2(), facets=bnd[np.isclose(mid[0], -length)], intorder=4)
    mean = asm(LinearForm(lambda v, w: v), inlet)  # int v ds over the inlet (length h = 1)
    outer = basis.get_dofs(facets=bnd[np.isclose(mid[0], far)
                                      | np.isclose(np.abs(mid[1]), far)]).all()
    phi = np.zeros(basis.N)
    phi[outer] = np.log(np.hypot(*basis.doflocs[:, outer])) / math.pi  # (Q/pi) ln r, Q = 1
    # U = 1 into the channel at x = -length: d phi/dn = -1 there
    phi = solve(*condense(A, -mean, x=phi, D=outer))
    constant = mean @ phi + length  # phi - U x in the channel
    assert constant == pytest.approx((math.log(2 / math.pi) - 1) / math.pi, rel=5e-4)


def test_rigid_face_radiation_refuses_bad_input():
    from skfem_narrowgap.fe.outer_air.rigid_panel import FreeRigidFaceRadiation, RigidFaceRadiation

    with pytest.raises(ValueError, match="motion must be one of"):
        RigidFaceRadiation(0.1, 0.1, "tilt")
    with pytest.raises(ValueError, match="lx must be > 0 m"):
        RigidFaceRadiation(-0.1, 0.1)
    with pytest.raises(ValueError, match="ly must be > 0 m"):
        FreeRigidFaceRadiation(0.1, 0.0)
