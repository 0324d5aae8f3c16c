"""Where export.py writes: a directory gets fixed file names inside it, a prefix loses the
format's suffix.

The values read back are compared with the arrays given to the writer (vertex fields) or with
the mesh itself, never with another output of export.py.
"""

import meshio
import numpy as np
import pytest
from meshio.xdmf import TimeSeriesReader

from skfem_narrowgap.coupled.loads import PointForce
from skfem_narrowgap.coupled.modes import coupled_modes
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.io.export import (
    write_fields,
    write_modes,
    write_plate,
    write_pressure,
    write_response,
    write_series,
)


@pytest.fixture(scope="module")
def system(paper_panel):
    """The paper's panel on 2 x 2 elements."""
    return paper_panel(10e-3, 2)


@pytest.fixture(scope="module")
def modes(system):
    return coupled_modes(system, 1)


@pytest.fixture(scope="module")
def response(system):
    return system.harmonic_response([5.0, 6.0], PointForce((0.1, 0.1)), fields=True)


def listing(d):
    return sorted(p.name for p in d.iterdir())


def test_write_modes_into_a_directory(tmp_path, system, modes):
    out = tmp_path / "exp"
    out.mkdir()
    paths = write_modes(out, system, modes)
    assert paths == [out / "plate.vtu", out / "gap.vtu"]
    assert listing(out) == ["gap.vtu", "plate.vtu"]
    assert listing(tmp_path) == ["exp"]  # nothing beside the directory (no exp_plate.vtu)
    plate = meshio.read(out / "plate.vtu")
    np.testing.assert_array_equal(plate.points[:, :2], system.plates[0].mesh.p.T)
    assert "mode_0_re" in plate.point_data
    paths = write_modes(out, system, modes, fmt="xdmf")
    assert paths == [out / "plate.xdmf", out / "gap.xdmf"]
    assert all(p.stat().st_size > 0 for p in paths)


def test_a_trailing_separator_names_a_directory(tmp_path, system, modes):
    out = tmp_path / "new"
    out.mkdir()
    paths = write_modes(f"{out}/", system, modes)
    assert [p.name for p in paths] == ["plate.vtu", "gap.vtu"]
    assert all(p.parent == out for p in paths)


@pytest.mark.parametrize(("prefix", "fmt", "names"), [
    ("b.vtu", "vtu", ["b_plate.vtu", "b_gap.vtu"]),
    ("b.VTU", "vtu", ["b_plate.vtu", "b_gap.vtu"]),
    ("b.xdmf", "xdmf", ["b_plate.xdmf", "b_gap.xdmf"]),
    ("b", "vtu", ["b_plate.vtu", "b_gap.vtu"]),
    ("run.v2", "vtu", ["run.v2_plate.vtu", "run.v2_gap.vtu"]),  # not a format suffix
])
def test_write_modes_prefix_loses_the_format_suffix(tmp_path, prefix, fmt, names, system, modes):
    paths = write_modes(tmp_path / prefix, system, modes, fmt=fmt)
    assert [p.name for p in paths] == names
    assert listing(tmp_path) == sorted(names)


def test_write_modes_prefix_with_the_other_format_is_an_error(tmp_path, system, modes):
    with pytest.raises(ValueError, match=r"prefix '.*b\.xdmf' ends in \.xdmf but fmt is 'vtu'"):
        write_modes(tmp_path / "b.xdmf", system, modes)
    assert listing(tmp_path) == []


def test_write_response_into_a_directory_and_with_a_suffix(tmp_path, system, response):
    out = tmp_path / "resp"
    out.mkdir()
    paths = write_response(out, system, response)
    assert paths == [out / "plate.xdmf", out / "gap.xdmf"]
    reader = TimeSeriesReader(out / "plate.xdmf")
    reader.read_points_cells()
    assert [reader.read_data(k)[0] for k in range(reader.num_steps)] == [5.0, 6.0]
    paths = write_response(tmp_path / "r.xdmf", system, response)
    assert [p.name for p in paths] == ["r_plate.xdmf", "r_gap.xdmf"]
    with pytest.raises(ValueError, match=r"ends in \.vtu but the format of write_response is "
                                         r"'xdmf'"):
        write_response(tmp_path / "r.vtu", system, response)


def test_single_field_writers_into_a_directory(tmp_path, system):
    mesh = rectangle_mesh(0.5, 0.3, 2, 2)
    z = np.arange(mesh.nvertices) * (1.0 + 2.0j)
    p = write_fields(tmp_path, mesh, {"z": z})
    assert p == tmp_path / "fields.vtu"
    np.testing.assert_array_equal(meshio.read(p).point_data["z_im"], 2.0 * np.arange(9))
    p = write_series(tmp_path, mesh, [(7.0, {"z": z})])
    assert p == tmp_path / "series.xdmf"
    reader = TimeSeriesReader(p)
    reader.read_points_cells()
    t, pd, _ = reader.read_data(0)
    assert t == 7.0
    np.testing.assert_array_equal(pd["z_re"], np.arange(9.0))
    s = system
    w = np.zeros(s.plates[0].basis.N)
    assert write_plate(tmp_path, s.plates[0], w) == tmp_path / "plate.vtu"
    pk = np.zeros(s.gap.basis.N)
    assert write_pressure(tmp_path, s.gap, pk) == tmp_path / "pressure.vtu"
    assert listing(tmp_path) == ["fields.vtu", "plate.vtu", "pressure.vtu", "series.xdmf"]


def test_the_empty_string_is_not_the_current_directory(tmp_path, monkeypatch, system, modes):
    monkeypatch.chdir(tmp_path)
    mesh = rectangle_mesh(0.5, 0.3, 2, 2)
    with pytest.raises(ValueError, match=r"path must end in one of \['\.vtu', '\.xdmf'\], "
                                         r"got ''"):
        write_fields("", mesh, {"z": np.zeros(9)})
    with pytest.raises(ValueError, match=r"prefix must name a file prefix or a directory, "
                                         r"got ''"):
        write_modes("", system, modes)
    assert listing(tmp_path) == []


@pytest.mark.parametrize("fmt", ["vtu", "xdmf"])
def test_write_modes_creates_missing_folders(tmp_path, fmt, system, modes):
    paths = write_modes(tmp_path / "out" / "L" / "modes", system, modes, fmt=fmt)
    assert paths == [tmp_path / "out" / "L" / f"modes_{n}.{fmt}" for n in ("plate", "gap")]
    assert listing(tmp_path / "out" / "L") == sorted(p.name for p in paths)
    assert all(p.stat().st_size > 0 for p in paths)
    # a trailing separator names a folder to create
    inside = write_modes(f"{tmp_path / 'new'}/", system, modes)
    assert inside == [tmp_path / "new" / "plate.vtu", tmp_path / "new" / "gap.vtu"]


def test_single_field_writers_and_response_create_missing_folders(tmp_path, system, response):
    mesh = system.plates[0].mesh
    values = np.arange(mesh.nvertices, dtype=float)
    for path in (tmp_path / "a" / "f.vtu", tmp_path / "b" / "c" / "f.xdmf"):
        assert write_fields(path, mesh, {"x": values}) == path and path.stat().st_size > 0
    assert write_series(tmp_path / "d" / "s.xdmf", mesh, [(1.0, {"x": values})]).is_file()
    out = write_response(tmp_path / "e" / "sweep", system, response)
    assert [p.parent for p in out] == [tmp_path / "e"] * 2 and all(p.is_file() for p in out)


def test_a_file_in_the_way_of_a_folder_is_named(tmp_path, system, modes):
    (tmp_path / "out").write_text("not a folder")
    with pytest.raises(ValueError, match=r"cannot write .*out.*a part of its folder .*out.* is "
                                         r"a file, not a folder"):
        write_modes(tmp_path / "out" / "modes", system, modes)
