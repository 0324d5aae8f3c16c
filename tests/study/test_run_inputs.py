"""A study in Python whose every point fails says so: a StudyWarning with the first error;
a script without the ``if __name__ == "__main__":`` guard on worker processes raises a
StudyError naming the guard."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from skfem_narrowgap.study import RigidResponse, Study, StudyWarning, grid, run_study
from skfem_narrowgap.study.run import _has_main_guard

TESTS = Path(__file__).resolve().parents[1]


def failing_build(params: dict):
    raise ValueError(f"no panel at h0 = {params['h0_m']} m")


def test_every_point_failed_warns_at_the_users_line():
    with pytest.warns(StudyWarning, match=r"every point of the study failed \(2 of 2\); the "
                                          r"first, point 0 \{'h0_m': 0.003\}: ValueError: no "
                                          r"panel at h0 = 0.003 m") as caught:
        Study(failing_build, grid(h0_m=[3e-3, 5e-3]), RigidResponse()).run()
    assert caught[0].filename == __file__
    with pytest.warns(StudyWarning) as caught:
        run_study(Study(failing_build, grid(h0_m=[3e-3]), RigidResponse()))
    assert caught[0].filename == __file__


def test_the_guard_is_recognised():
    assert _has_main_guard('if __name__ == "__main__":\n    run()\n')
    assert _has_main_guard("if '__main__' == __name__:\n    run()\n")
    assert not _has_main_guard("run()\n")


def test_a_script_without_the_main_guard_is_named(tmp_path):
    script = tmp_path / "no_guard.py"
    script.write_text(textwrap.dedent(f"""
        import sys
        sys.path[:0] = [{str(TESTS / "study")!r}, {str(TESTS)!r}]
        from study_models import build_rigid
        from skfem_narrowgap.study import RigidResponse, Study, grid
        print(Study(build_rigid, grid(h0_m=[3e-3, 5e-3]), RigidResponse()).run(workers=1))
    """))
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                         timeout=300, cwd=tmp_path)
    assert run.returncode != 0
    last = run.stderr.strip().splitlines()[-1]
    assert last.startswith("skfem_narrowgap.study.result.StudyError: all 2 points of the "
                           "study failed")
    assert f'the script {script} has no `if __name__ == "__main__":` guard' in last
    assert "docs/study.rst" in last


def test_more_workers_than_the_machine_takes():
    import os

    n = 4 * (os.cpu_count() or 1) + 1
    with pytest.raises(ValueError, match=rf"workers = {n} is more than 4 local processes per "
                                         rf"core .*valid range \[1, {n - 1}\]"):
        Study(failing_build, grid(h0_m=[3e-3]), RigidResponse()).run(workers=n)
