"""Study files checked as a whole before anything runs: the model and rarefaction of every
point go together, the force and the output points lie on every mesh, and the sizes (points,
frequencies, mesh cells, modes) are within the limit. Each mistake is one line naming the
key, its value and what is valid; ``narrowgap study`` exits 2 and computes nothing."""

from __future__ import annotations

from pathlib import Path

import pytest
from test_files import BASE as MODES_BASE
from test_files import write

from skfem_narrowgap.cli import main
from skfem_narrowgap.study.files.keys import StudyFileError
from skfem_narrowgap.study.files.read import read_study

ROOT = Path(__file__).resolve().parents[2]

#: test_files' panel with a harmonic response (a force, two frequencies)
BASE = MODES_BASE.replace('what = "modes"', 'what = "harmonic"\nfrequency_hz = [5.0, 10.0]\n'
                                            'force_at_m = [0.2, 0.1]')


@pytest.mark.parametrize("change, message", [
    (("h0_m = [3e-3, 5e-3]", 'h0_m = 3e-3\nrarefaction = "transition"'),
     "gap.rarefaction = 'transition' needs gap.model = 'reynolds' (Veijola's flow factor of "
     "the squeeze-film model), got gap.model = 'viscothermal'; use rarefaction = 'slip'"),
    (("h0_m = [3e-3, 5e-3]",
      'h0_m = 3e-3\nmodel = ["reynolds", "inviscid"]\nrarefaction = ["none", "transition"]'),
     "got gap.model = 'inviscid' (point 3: {'model': 'inviscid', 'rarefaction': "
     "'transition'})"),
    (("force_at_m = [0.2, 0.1]", "force_at_m = [0.9, 0.1]"),
     "compute.force_at_m = (0.9, 0.1) m lies outside the plate mesh (the rectangle), 0.4 m "
     "from it (valid: a point on the mesh, which spans x in [-0.5, 0.5] m"),
    (("force_at_m = [0.2, 0.1]", "force_at_m = [0.2, 0.1]\nplate_points_m = [[0, 0], [0, 1]]"),
     "compute.plate_points_m[1] = (0, 1) m lies outside the plate mesh (the rectangle)"),
    (("force_at_m = [0.2, 0.1]", "force_at_m = [0.2, 0.1]\npressure_points_m = [[-0.6, 0]]"),
     "compute.pressure_points_m = (-0.6, 0) m lies outside the gap mesh (the rectangle)"),
    (("frequency_hz = [5.0, 10.0]",
      "frequency_hz = { start = 2.0, stop = 30.0, count = 1000000000 }"),
     "compute.frequency_hz.count = 1000000000 is not valid: it gives 1,000,000,000 "
     "frequencies, more than the limit of 100,000 (memory and time grow with it: nothing was "
     "computed); give fewer, or set the environment variable NARROWGAP_MAX_SIZE=1000000000"),
    (('what = "harmonic"\nfrequency_hz = [5.0, 10.0]\nforce_at_m = [0.2, 0.1]',
      'what = "modes"\nn_modes = 300'),
     "compute.n_modes = 300 is not valid: the plate on the rectangle of 4 x 4 elements has "
     "100 degrees of freedom, so 100 modes at most"),
    (("elements = 4", "elements = 100000"),
     "mesh.elements = 100000 is not valid: it gives 10,000,000,000 mesh cells"),
    (("elements = 4", 'elements = [4, 400]\nkind = "tri"'),
     "mesh.elements = 400 is not valid: it gives 320,000 mesh cells"),
    (("h0_m = [3e-3, 5e-3]", "h0_m = [" + ", ".join(f"{i}e-4" for i in range(1, 501)) + "]\n"
      'model = ["viscothermal", "isothermal", "adiabatic", "inviscid", "reynolds"]\n[gas]\n'
      "pressure_pa = [" + ", ".join(f"{1000 + i}.0" for i in range(50)) + "]"),
     "study.grid = 'product' is not valid: it gives 125,000 points (500 values of gap.h0_m x "
     "5 values of gap.model x 50 values of gas.pressure_pa)"),
])
def test_a_study_file_is_checked_as_a_whole(tmp_path, capsys, change, message):
    path = write(tmp_path, BASE.replace(*change))
    with pytest.raises(StudyFileError) as info:
        read_study(path)
    assert str(info.value).startswith("s.toml: ") and message in str(info.value)
    assert main(["study", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and message in err
    assert not (tmp_path / "o").exists()  # nothing ran


def test_modes_and_points_on_a_mesh_file(tmp_path):
    """n_modes beyond the size limit, and a point in the hole of a Gmsh mesh."""
    mesh = (ROOT / "meshes" / "holed_panel_tri.msh").as_posix()
    text = BASE.replace("rectangle_m = [0.5, 0.4]\nelements = 4", f'file = "{mesh}"') \
        .replace('left = "clamped"', 'left = "simply_supported"') \
        .replace("[compute]", 'open = ["left", "right", "top", "bottom"]\n[compute]', 1)
    with pytest.raises(StudyFileError, match=r"compute.force_at_m = \(0.2, 0.1\) m lies "
                                             r"outside the plate mesh \(the mesh .*holed"):
        read_study(write(tmp_path, text))  # the hole: radius 0.05 m at (0.2, 0.1)
    modes = BASE.split("[compute]")[0] + '[compute]\nwhat = "modes"\nn_modes = 100001\n'
    with pytest.raises(StudyFileError, match="compute.n_modes = 100001 is not valid: it gives "
                                             "100,001 modes, more than the limit"):
        read_study(write(tmp_path, modes))


def test_zip_pairs_transition_with_reynolds_only(tmp_path):
    text = BASE.replace("h0_m = [3e-3, 5e-3]", 'h0_m = [3e-4, 5e-4]\nmodel = ["reynolds", '
                        '"viscothermal"]\nrarefaction = ["transition", "slip"]')
    spec = read_study(write(tmp_path, '[study]\ngrid = "zip"\n' + text))
    assert [p["rarefaction"] for p in spec.study.points] == ["transition", "slip"]


def test_the_size_is_checked_before_any_mesh_file_is_read(tmp_path):
    """1000 gap widths x 5 models x 200 meshes: refused at once (the mesh files, which do
    not even exist here, are not read first)."""
    meshes = ", ".join(f'"m{i}.msh"' for i in range(200))
    gaps = ", ".join(f"{i + 1}e-5" for i in range(1000))
    text = BASE.replace("rectangle_m = [0.5, 0.4]\nelements = 4", f"file = [{meshes}]") \
        .replace("h0_m = [3e-3, 5e-3]", f"h0_m = [{gaps}]\nmodel = ['viscothermal', "
                 "'isothermal', 'adiabatic', 'inviscid', 'reynolds']")
    with pytest.raises(StudyFileError, match=r"s.toml: study.grid = 'product' is not valid: it "
                                             r"gives 1,000,000 points \(200 values of "
                                             r"mesh.file x 1000 values of gap.h0_m x 5 values "
                                             r"of gap.model\)"):
        read_study(write(tmp_path, text))
