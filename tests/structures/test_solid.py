r"""The face of a 3-D elastic solid as a structure (structures/solid.py: SolidFace).

References, all independent of solid.py:

* polynomial displacement fields, interpolated at the solid's DOF points, whose trace on the
  face is known in closed form (and its integrals against the gap's 1, x);
* the face's area and vertices from the solid mesh's boundary;
* the Mindlin plate's exact frequencies of a simply supported rectangle (a 3 x 3 eigenproblem
  per Navier term, solved here) and Kirchhoff's closed form;
* the package's Kirchhoff panel (``Plate`` on BFS, ``CoupledPanel``, ``coupled_modes``) over
  the same gap, for the coupled frequencies and damping ratios;
* a stiff block on springs against ``1 / (k - omega^2 m - Z(omega))`` with the rigid heave
  load Z of ``RigidGapFE`` on the same gap.

SI units, time dependence exp(i omega t).
"""

import numpy as np
import pytest
import scipy.linalg as sl
import scipy.sparse as sp
import scipy.sparse.linalg as sla
from skfem import (
    Basis,
    BilinearForm,
    ElementHex1,
    ElementHex2,
    ElementHexS2,
    ElementTetP1,
    ElementTetP2,
    ElementVector,
    MeshHex,
    MeshQuad,
    MeshTet,
)
from skfem.helpers import dot
from skfem.models.elasticity import lame_parameters, linear_elasticity

from skfem_narrowgap.coupled.loads import PointForce
from skfem_narrowgap.coupled.modes import coupled_modes
from skfem_narrowgap.coupled.panel import CoupledPanel
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.gap.rigid_wall import RigidGapFE
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.fe.plates.material import PlateMaterial
from skfem_narrowgap.structures.contract import check_structure
from skfem_narrowgap.structures.solid import SolidFace

E, NU, RHO = 70e9, 0.3, 2700.0  # aluminium
LX, LY = 0.15, 0.10  # half-lengths of the plates, m: a = 0.3, b = 0.2
SIDES = ("left", "right", "front", "back")


def box(lx, ly, z0, z1, nx, ny, nz, tet=False, x0=None):
    """A box [-lx, lx] x [-ly, ly] x [z0, z1] (m) with boundaries left/right (x), front/back
    (y), bottom/top (z)."""
    axes = (np.linspace(-lx, lx, nx + 1), np.linspace(-ly, ly, ny + 1),
            np.linspace(z0, z1, nz + 1))
    mesh = (MeshTet if tet else MeshHex).init_tensor(*axes)
    at = lambda i, v: (lambda x: np.isclose(x[i], v))  # noqa: E731
    return mesh.with_boundaries({"left": at(0, -lx), "right": at(0, lx), "front": at(1, -ly),
                                 "back": at(1, ly), "bottom": at(2, z0), "top": at(2, z1)})


# ------------------------------------------------------------------ trace and face geometry
# u_z fields in each element's space (serendipity: no x^2 y^2), cubic terms with z
FIELDS = {
    ElementHex1: lambda x, y, z: 1 + 2 * x - y + 3 * x * y + 5 * x * y * z,
    ElementHex2: lambda x, y, z: 1 + x - 2 * y**2 + 4 * x**2 * y**2 + 3 * x * y * z**2,
    ElementHexS2: lambda x, y, z: 1 + x - 2 * y**2 + 4 * x**2 * y + 3 * x * y * z,
    ElementTetP1: lambda x, y, z: 1 + 2 * x - y + 7 * z,
    ElementTetP2: lambda x, y, z: 1 + x - 2 * y**2 + 4 * x * y + 3 * x * z,
}


@pytest.mark.parametrize("element", list(FIELDS))
def test_trace_is_exact_and_face_is_the_boundary(element):
    """u_z of a polynomial field in the element's space, nodal-interpolated on a solid above
    its face z = 0.02 m, is reproduced exactly on the face at arbitrary points; u_x and u_y do
    not leak into w; the face's area, its vertices and ``int w dA``, ``int x w dA`` through a
    gap (on the face's own mesh, and on another mesh by probes) are the closed forms."""
    tet = element in (ElementTetP1, ElementTetP2)
    lx, ly, z0 = 0.1, 0.06, 0.02
    mesh = box(lx, ly, z0, z0 + 0.01, 3, 2, 2, tet=tet)
    solid = SolidFace(mesh, E, NU, RHO, "bottom", element=element())
    check_structure(solid)
    assert solid.above and solid.z_face == pytest.approx(z0)
    # an independent interpolation: skfem's own vector basis and its DOF points
    basis = Basis(mesh, ElementVector(element()), intorder=1)
    assert basis.N == solid.ndofs
    f = FIELDS[element]
    x = basis.doflocs
    u = np.zeros(basis.N)
    for comp, g in ((0, lambda x, y, z: 7 + x * z), (1, lambda x, y, z: -3 * y), (2, f)):
        sub = np.asarray(basis.split_indices()[comp])
        u[sub] = g(*x[:, sub])
    rng = np.random.default_rng(1)
    pts = np.vstack([rng.uniform(-lx, lx, 20), rng.uniform(-ly, ly, 20)])
    w = solid.normal_displacement(pts) @ u
    np.testing.assert_allclose(w, f(pts[0], pts[1], z0), rtol=1e-12, atol=1e-12)
    # geometry: vertices of the face mesh = vertices of the boundary's facets
    nodes = np.unique(mesh.facets[:, mesh.boundaries["bottom"]])
    got = sorted(map(tuple, np.round(solid.face.mesh.p.T, 12)))
    assert got == sorted(map(tuple, np.round(mesh.p[:2, nodes].T, 12)))
    r = solid.rigid_translation()
    assert r @ solid.face.area_matrix() @ r == pytest.approx(4 * lx * ly, rel=1e-12)
    assert r @ solid.mass() @ r == pytest.approx(RHO * 4 * lx * ly * 0.01, rel=1e-12)
    # int w dA and int x w dA (gap Q1 interpolates 1 and x exactly), in closed form
    X, Y = np.polynomial.legendre.leggauss(6)[0], np.polynomial.legendre.leggauss(6)[1]
    gx, gy = np.meshgrid(lx * X, ly * X)
    wq = np.outer(Y, Y) * lx * ly
    exact = [np.sum(wq * f(gx, gy, z0)), np.sum(wq * gx * f(gx, gy, z0))]
    for gap_mesh in (rectangle_mesh(lx, ly, 5, 4, "tri" if tet else "quad"),
                     solid.face.mesh):
        gap = GapFE(gap_mesh, h0=1e-3, intorder=6)
        C = solid.face.coupling(gap)
        ones, xs = np.ones(gap.basis.N), gap.basis.doflocs[0]
        got = [ones @ C @ u, xs @ C @ u]
        np.testing.assert_allclose(got, exact, rtol=1e-10)


def test_face_mesh_names_the_edges_on_the_side_boundaries():
    """The face mesh has "perimeter" and the side boundaries' edges under their names: a gap
    on it opens there."""
    solid = SolidFace(box(0.1, 0.05, 0.0, 0.01, 4, 2, 1), E, NU, RHO, element=ElementHex1())
    fm = solid.face.mesh
    assert set(fm.boundaries) == {"perimeter", *SIDES}
    mid = {k: fm.p[:, fm.facets[:, v]].mean(axis=1) for k, v in fm.boundaries.items()}
    np.testing.assert_allclose(mid["left"][0], -0.1)
    np.testing.assert_allclose(mid["back"][1], 0.05)
    assert fm.boundaries["perimeter"].size == 12
    GapFE(fm, h0=1e-3, open=("left", "right"))  # accepted


# ------------------------------------------------------------------ vacuum modes
def kirchhoff_hz(m, n, h, a=2 * LX, b=2 * LY):
    """Simply supported Kirchhoff plate: (pi / 2) ((m/a)^2 + (n/b)^2) sqrt(D / (rho h))."""
    D = E * h**3 / (12 * (1 - NU**2))
    return np.pi / 2 * ((m / a) ** 2 + (n / b) ** 2) * np.sqrt(D / (RHO * h))


def mindlin_hz(m, n, h, a=2 * LX, b=2 * LY, kappa=np.pi**2 / 12):
    """Simply supported (hard: the rotation along the edge held) Mindlin plate: w = W sin sin,
    psi_x = X cos sin, psi_y = Y sin cos; the lowest root of the 3 x 3 problem of bending
    D, shear kappa G h and rotary inertia rho h^3 / 12. Expanded, its relative difference to
    Kirchhoff is -(k h)^2 (1 + 2 / (kappa (1 - nu))) / 24, k^2 = (m pi/a)^2 + (n pi/b)^2."""
    al, be = m * np.pi / a, n * np.pi / b
    D, S = E * h**3 / (12 * (1 - NU**2)), kappa * E / (2 * (1 + NU)) * h
    twist = D * (NU + (1 - NU) / 2) * al * be
    K = np.array([[S * (al**2 + be**2), S * al, S * be],
                  [S * al, D * (al**2 + (1 - NU) / 2 * be**2) + S, twist],
                  [S * be, twist, D * (be**2 + (1 - NU) / 2 * al**2) + S]])
    M = np.diag([RHO * h, RHO * h**3 / 12, RHO * h**3 / 12])
    return np.sqrt(sl.eigh(K, M, eigvals_only=True)[0]) / (2 * np.pi)


def vacuum_hz(solid, fixed, k):
    free = np.setdiff1d(np.arange(solid.ndofs), fixed)
    K, M = solid.stiffness()[free][:, free], solid.mass()[free][:, free]
    lam = sla.eigsh(K.tocsc(), k, M.tocsc(), sigma=0, which="LM")[0]
    return np.sqrt(np.abs(np.sort(lam))) / (2 * np.pi)


@pytest.mark.slow
def test_thick_plate_vacuum_modes_are_mindlins():
    """A simply supported plate a x b = 0.3 x 0.2 m, h = 10 mm (a / h = 30; quadratic
    serendipity hexahedra, 24 x 16 x 1): its first three frequencies (modes (1,1), (2,1),
    (1,2)) lie within 0.4 % of Mindlin's and 0.66 %, 1.25 %, 1.97 % below Kirchhoff's, the
    shear deformation and rotary inertia the solid has and Kirchhoff's plate has not: the
    solid's difference to Mindlin is below 0.3 of Mindlin's to Kirchhoff. Holding u_z only
    ("w", the soft support: twist free) is softer still."""
    h = 10e-3
    solid = SolidFace(box(LX, LY, 0.0, h, 24, 16, 1), E, NU, RHO, element=ElementHexS2())
    f = vacuum_hz(solid, solid.dofs_for(dict.fromkeys(SIDES, "simply_supported")), 3)
    mn = [(1, 1), (2, 1), (1, 2)]
    fm = np.array([mindlin_hz(m, n, h) for m, n in mn])
    fk = np.array([kirchhoff_hz(m, n, h) for m, n in mn])
    print("solid", f, "Mindlin", fm, "Kirchhoff", fk, "solid/Mindlin - 1", f / fm - 1,
          "Mindlin/Kirchhoff - 1", fm / fk - 1)
    assert np.all(np.abs(f / fm - 1) < 4e-3)
    assert np.all(np.abs(f / fm - 1) < 0.3 * np.abs(fm / fk - 1))
    soft = vacuum_hz(solid, solid.dofs_for(dict.fromkeys(SIDES, "w")), 6)
    assert np.allclose(soft[:3], 0.0, atol=1e-3 * f[0])  # in-plane rigid motions, unheld
    assert np.all(soft[3:] < f)


# ------------------------------------------------------------------ coupled: Kirchhoff limit
H_THIN, H0 = 3e-3, 5e-3  # a / h = 100, b / h = 67; gap 5 mm


@pytest.mark.slow
def test_thin_solid_plate_over_a_gap_converges_to_kirchhoff():
    """A simply supported aluminium plate 0.3 x 0.2 x 0.003 m (a / h = 100; serendipity
    hexahedra, one layer) over a 5 mm gap open at its perimeter, the gap on the same 12 x 8
    mesh for both: the first three coupled frequencies and damping ratios of the solid
    converge, as its mesh is refined (6 x 4, 12 x 8, 18 x 12), to the Kirchhoff panel's
    within 1 %. The expected difference at convergence is Mindlin's (hard support:
    ``u_z = 0`` and the edge-tangent displacement 0 on the side faces), relatively
    -(k h)^2 (1 + 2 / (kappa (1 - nu))) / 24: -0.06 %, -0.11 %, -0.18 % in vacuum (modes
    (1,1), (2,1), (1,2)); the damping ratios follow the frequencies."""
    plate = Plate(rectangle_mesh(LX, LY, 12, 8),
                  PlateMaterial.isotropic(E=E, nu=NU, thickness=H_THIN, density=RHO))
    edges = dict.fromkeys(("left", "right", "bottom", "top"), "simply_supported")
    ref = coupled_modes(CoupledPanel(plate, edges, GapFE(rectangle_mesh(LX, LY, 12, 8),
                                                         h0=H0)), 3)
    df, dz = [], []
    for n in (6, 12, 18):
        solid = SolidFace(box(LX, LY, 0.0, H_THIN, n, 2 * n // 3, 1), E, NU, RHO,
                          element=ElementHexS2())
        panel = CoupledPanel(solid, dict.fromkeys(SIDES, "simply_supported"),
                             GapFE(rectangle_mesh(LX, LY, 12, 8), h0=H0))
        r = coupled_modes(panel, 3)
        df.append(r.frequency_hz / ref.frequency_hz - 1)
        dz.append(r.damping_ratio / ref.damping_ratio - 1)
        print(f"{n} x {2 * n // 3}: f = {r.frequency_hz} Hz, zeta = {r.damping_ratio}, "
              f"df = {df[-1]}, dzeta = {dz[-1]}")
    print(f"Kirchhoff: f = {ref.frequency_hz} Hz, zeta = {ref.damping_ratio}")
    df, dz = np.abs(df), np.abs(dz)
    assert np.all(df[-1] < 1e-2) and np.all(dz[-1] < 1e-2)
    assert np.all(df[1] < df[0]) and np.all(df[2] < df[1])  # converging
    assert np.all(ref.vacuum_share > 0.9)  # three plate modes, not the gap's own


# ------------------------------------------------------------------ rigid limit
class SprungSolid(SolidFace):
    """A SolidFace with springs on u_z at the four top corners (k / 4 each)."""

    def __init__(self, mesh, E, k, **kw):
        super().__init__(mesh, E, 0.3, 7800.0, element=ElementHex1(), **kw)
        nodal = Basis(mesh, ElementVector(ElementHex1()), intorder=1).nodal_dofs
        top = mesh.nodes_satisfying(lambda x: np.isclose(x[2], x[2].max()) &
                                    np.isclose(np.abs(x[0]), 0.1) &
                                    np.isclose(np.abs(x[1]), 0.1))
        assert top.size == 4
        d = nodal[2, top]
        self._K = (self._K + sp.csr_matrix((np.full(4, k / 4), (d, d)),
                                           shape=self._K.shape)).tocsr()


def block_errors(E_block):
    """A steel block 0.2 x 0.2 x 0.02 m on corner springs over a 2 mm gap, a unit force at
    the centre of its face: the largest relative differences, over frequencies through the
    heave resonance, of (1) its air load per unit heave, ``int p dA / mean(w)``, from the
    rigid heave load Z of RigidGapFE on the same gap and (2) its dynamic stiffness, ``1 /
    receptance`` at two points, from ``k - omega^2 m - Z``, relative to k."""
    mass, k = 7800.0 * 0.2 * 0.2 * 0.02, 2.5e4
    solid = SprungSolid(box(0.1, 0.1, 0.0, 0.02, 4, 4, 1), E_block, k)
    gap = GapFE(rectangle_mesh(0.1, 0.1, 8, 8), h0=2e-3)
    panel = CoupledPanel(solid, None, gap)
    f = np.array([3.0, 8.0, 10.0, 11.0, 14.0, 30.0])  # heave at 10.1 Hz in vacuum
    r = panel.harmonic_response(f, PointForce((0.0, 0.0)),
                                plate_points=[(0.0, 0.0), (0.06, -0.03)], method="direct")
    om = 2 * np.pi * f
    Z = RigidGapFE(gap).heave_load(om)
    area = 0.2 * 0.2
    w_mean = r.displacement[0] @ solid.face.area_matrix() @ solid.rigid_translation() / area
    air = r.pressure @ gap.rigid_load_vectors[:, 0]
    load_error = np.max(np.abs(air / w_mean / Z - 1))
    dynamic = 1 / r.transfer() - (k - om**2 * mass - Z)[:, None]
    return load_error, np.max(np.abs(dynamic)) / k


def test_stiff_block_on_springs_is_the_rigid_heave():
    """A stiff block (E = 20 TPa, 100 times steel's) on springs: its air load per unit heave
    is RigidGapFE's within 1e-4, and its dynamic stiffness ``k - omega^2 m - Z`` within 1e-4
    of k (Z the rigid heave load of RigidGapFE on the same gap). With steel's E the
    dynamic stiffness differs about 100 times more: the block's flexibility (its bending
    between the springs at the top corners and the force at the bottom's centre, 1e-3 of k
    at 30 Hz where omega^2 m is 8 k), nothing else."""
    stiff, soft = block_errors(2e13), block_errors(2e11)
    print(f"rigid limit: air load, dynamic stiffness differences: E = 20 TPa {stiff}, "
          f"E = 200 GPa {soft}")
    assert stiff[0] < 1e-4 and stiff[1] < 1e-4
    assert soft[0] < 1e-4 and 50 < soft[1] / stiff[1] < 200


# ------------------------------------------------------------------ supports and errors
def test_supports():
    """Clamped holds all three components on the boundary, "w" u_z only, simple support
    u_z and the edge-tangent one; a point support is u_z at the nearest face vertex."""
    mesh = box(0.1, 0.05, 0.0, 0.01, 4, 2, 1)
    solid = SolidFace(mesh, E, NU, RHO, element=ElementHex1())
    basis = Basis(mesh, ElementVector(ElementHex1()), intorder=1)
    left = basis.get_dofs("left")
    np.testing.assert_array_equal(solid.dofs_for({"left": "clamped"}), np.sort(left.all()))
    np.testing.assert_array_equal(solid.dofs_for({"left": "w"}), np.sort(left.all("u^3")))
    np.testing.assert_array_equal(solid.dofs_for({"left": "simply_supported"}),
                                  np.sort(np.r_[left.all("u^2"), left.all("u^3")]))
    assert solid.dofs_for({"left": "free"}).size == 0
    corner = mesh.nodes_satisfying(lambda x: np.isclose(x[0], 0.1) & np.isclose(x[1], 0.05)
                                   & np.isclose(x[2], 0.0))
    np.testing.assert_array_equal(solid.dofs_for({}, point_supports=[(0.1, 0.05)]),
                                  basis.nodal_dofs[2, corner])
    assert np.allclose(solid.stiffness() @ solid.rigid_translation(), 0.0,
                       atol=1e-6 * abs(solid.stiffness()).max())


def test_own_matrices_are_the_isotropic_solid():
    """``from_matrices`` with scikit-fem's own linear_elasticity form and a mass form gives
    the K, M and face of the isotropic constructor (whose stiffness form is its own)."""
    mesh = box(0.1, 0.05, 0.0, 0.01, 3, 2, 2)
    solid = SolidFace(mesh, E, NU, RHO, element=ElementHex2())
    basis = Basis(mesh, ElementVector(ElementHex2()), intorder=4)
    own = SolidFace.from_matrices(basis, linear_elasticity(*lame_parameters(E, NU)),
                                  BilinearForm(lambda u, v, _: RHO * dot(u, v)))
    for a, b in ((own.stiffness(), solid.stiffness()), (own.mass(), solid.mass())):
        assert abs(a - b).max() < 1e-12 * abs(b).max()
    assert abs(own.face.trace - solid.face.trace).max() == 0
    with pytest.raises(ValueError, match="ElementVector"):
        SolidFace.from_matrices(Basis(mesh, ElementHex1()), sp.eye(mesh.nvertices),
                                sp.eye(mesh.nvertices))


def test_bad_inputs():
    mesh = box(0.1, 0.05, 0.0, 0.01, 2, 2, 1)
    with pytest.raises(ValueError, match="mesh must be 3-D"):
        SolidFace(MeshQuad(), E, NU, RHO)
    with pytest.raises(ValueError, match=r"boundaries \['back', 'bottom', 'front'"):
        SolidFace(mesh, E, NU, RHO, "underside")
    with pytest.raises(ValueError, match="'left' is planar but not normal to z"):
        SolidFace(mesh, E, NU, RHO, "left")
    bent = box(0.1, 0.05, 0.0, 0.01, 2, 2, 1)
    bent = type(bent)(bent.p + np.array([[0], [0], [1e-3]]) * (bent.p[0] > 0.05), bent.t,
                      _boundaries=bent.boundaries)
    with pytest.raises(ValueError, match=r"'bottom' must be a plane z = const.*up to"):
        SolidFace(bent, E, NU, RHO)
    for nu in (0.5, -1.0, 0.7):
        with pytest.raises(ValueError, match=r"nu must be a Poisson's ratio in \(-1, 0.5\)"):
            SolidFace(mesh, E, nu, RHO)
    with pytest.raises(ValueError, match="E must be"):
        SolidFace(mesh, -1.0, NU, RHO)
    with pytest.raises(ValueError, match="density must be"):
        SolidFace(mesh, E, NU, 0.0)
    with pytest.raises(ValueError, match="element ElementTetP2 is for RefTet"):
        SolidFace(mesh, E, NU, RHO, element=ElementTetP2())
    solid = SolidFace(mesh, E, NU, RHO, element=ElementHex1())
    with pytest.raises(ValueError, match="unknown boundary 'edge'"):
        solid.dofs_for({"edge": "clamped"})
    with pytest.raises(ValueError, match="condition for 'left' must be one of"):
        solid.dofs_for({"left": "pinned"})
    with pytest.raises(ValueError, match="'top' cannot be simply supported"):
        solid.dofs_for({"top": "simply_supported"})
    with pytest.raises(ValueError, match="points"):
        solid.normal_displacement([(0.5, 0.0)])
