"""Export of results with the panel that computed them (io/export.py, coupled/panel.py): a
response or modes carry the panel's fingerprint, and writing them with another panel whose
DOF counts happen to match is refused instead of putting the DOFs on the wrong vertices.

References independent of the code under test: two panels built here with equal DOF counts
but other meshes (a stretched rectangle, the same vertices renumbered), and the identity of
the files written with a panel and with its copy for another gap width.
"""

import dataclasses
import pickle

import meshio
import numpy as np
import pytest
from skfem import MeshQuad1

from skfem_narrowgap.coupled.harmonic_result import HarmonicResponse
from skfem_narrowgap.coupled.loads import PointForce
from skfem_narrowgap.coupled.modes_result import CoupledModes
from skfem_narrowgap.coupled.panel import CoupledPanel
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.io.export import write_modes, write_response

BCS = {"left": "simply_supported", "right": "simply_supported"}


def build(mesh, material, h0=5e-3):
    return CoupledPanel(Plate(mesh, material), BCS, GapFE(mesh, h0=h0))


def renumbered(mesh):
    """The same mesh with its vertices numbered backwards (same DOF counts, other DOF map)."""
    n = mesh.nvertices
    order = np.arange(n)[::-1]
    new = np.empty(n, dtype=int)
    new[order] = np.arange(n)
    return MeshQuad1(mesh.p[:, order], new[mesh.t])


@pytest.fixture(scope="module")
def panels(panel_material):
    a = build(rectangle_mesh(0.5, 0.4, 4, 4), panel_material)
    stretched = build(rectangle_mesh(0.6, 0.3, 4, 4), panel_material)
    mesh = rectangle_mesh(0.5, 0.4, 4, 4)
    other = renumbered(mesh)
    shuffled = CoupledPanel(Plate(other, panel_material), None, GapFE(other, h0=5e-3,
                                                                        open=()))
    return a, stretched, shuffled


@pytest.fixture(scope="module")
def response(panels):
    return panels[0].harmonic_response([5.0, 9.0], PointForce((0.1, 0.1)))


def fake_modes(panel, fingerprint):
    """Two 'modes' with the panel's DOF counts (the values do not matter for the check)."""
    n = [pl.ndofs for pl in panel.plates]
    ones = np.ones(2)
    return CoupledModes(
        omega=np.array([10.0 + 1j, 20.0 + 1j]), vacuum_frequency_hz=ones,
        generalized_mass=ones, plate_shapes=[np.ones((k, 2), dtype=complex) for k in n],
        pressure_shapes=np.ones((panel.gap.basis.N, 2), dtype=complex),
        shear_wave_number=None, residual=ones, omega_change=ones,
        iterations=np.ones(2, dtype=int), omega_reduced=ones.astype(complex), tol=1e-10,
        vacuum_mode=np.zeros(2, dtype=int), vacuum_share=ones,
        panel_fingerprint=fingerprint)


def test_the_panels_match_in_dof_counts_but_not_in_fingerprint(panels, panel_material):
    a, stretched, shuffled = panels
    for other in (stretched, shuffled):
        assert [pl.ndofs for pl in other.plates] == [pl.ndofs for pl in a.plates]
        assert other.gap.basis.N == a.gap.basis.N
        assert other.fingerprint != a.fingerprint
    assert len(a.fingerprint) == 16 and int(a.fingerprint, 16) >= 0
    assert a.fingerprint == a.fingerprint  # cached, stable
    rebuilt = build(rectangle_mesh(0.5, 0.4, 4, 4), panel_material)
    assert rebuilt.fingerprint == a.fingerprint


def test_response_carries_the_fingerprint_and_export_refuses_another_panel(panels, response,
                                                                          tmp_path):
    a, stretched, shuffled = panels
    assert response.panel_fingerprint == a.fingerprint
    write_response(tmp_path / "ok", a, response)
    for other in (stretched, shuffled):
        with pytest.raises(ValueError) as err:
            write_response(tmp_path / "bad", other, response)
        text = str(err.value)
        assert text.startswith("this response was computed on another panel: "
                               f"response.panel_fingerprint = {a.fingerprint!r}, but "
                               f"system.fingerprint = {other.fingerprint!r}")
    assert not list(tmp_path.glob("bad*"))


def test_modes_carry_the_fingerprint_through_select(panels, tmp_path):
    a, stretched, _ = panels
    modes = fake_modes(a, a.fingerprint)
    one = modes.select([1])
    assert one.panel_fingerprint == a.fingerprint and len(one) == 1
    files = write_modes(tmp_path / "first", a, one)
    assert [f.name for f in files] == ["first_plate.vtu", "first_gap.vtu"]
    assert sorted(meshio.read(files[0]).point_data)[:2] == ["mode_0_abs", "mode_0_im"]
    with pytest.raises(ValueError, match=r"^these modes were computed on another panel: "
                                         r"modes.panel_fingerprint = "):
        write_modes(tmp_path / "bad", stretched, one)
    with pytest.raises(ValueError, match="another panel"):
        write_modes(tmp_path / "bad", stretched, modes, fmt="xdmf")


def test_results_without_a_fingerprint_are_not_checked(panels, response, tmp_path):
    a, stretched, _ = panels
    unknown = dataclasses.replace(response, panel_fingerprint=None)
    # the old constructors still work (the field defaults to None)
    assert HarmonicResponse(response.frequency_hz, None, None, [], np.zeros((2, 0)),
                            "N").panel_fingerprint is None
    write_response(tmp_path / "anyway", stretched, unknown)
    write_modes(tmp_path / "anyway", stretched, fake_modes(stretched, None))


def test_another_gap_width_keeps_the_fingerprint_and_writes_the_same_files(panels, tmp_path):
    a = panels[0]
    wide = a.with_gap_parameters(h0=20e-3)
    assert wide.fingerprint == a.fingerprint
    r = wide.harmonic_response([5.0], PointForce((0.1, 0.1)))
    assert r.panel_fingerprint == a.fingerprint
    one = write_response(tmp_path / "one", wide, r)
    two = write_response(tmp_path / "two", a, r)
    for f, g in zip(one, two, strict=True):
        assert f.read_text().replace("one_", "") == g.read_text().replace("two_", "")


def test_pickled_panel_keeps_its_fingerprint(panels):
    a = panels[0]
    assert pickle.loads(pickle.dumps(a)).fingerprint == a.fingerprint
