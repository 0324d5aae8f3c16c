"""BLAS threads inside the solvers (:mod:`skfem_narrowgap.solvers.threads`): one by default,
the user's own setting respected, the caller's threads restored, errors for bad settings.

The thread counts are read back from the BLAS libraries themselves (threadpoolctl), in fresh
processes where the environment matters (it is read when numpy loads).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from threadpoolctl import threadpool_info

from skfem_narrowgap.solvers import threads
from skfem_narrowgap.solvers.threads import (
    blas_threads,
    set_blas_threads,
    solver_threads,
)

CHILD = """
import json
from threadpoolctl import threadpool_info
import numpy as np
from skfem_narrowgap.solvers.threads import blas_threads, solver_threads
outside = sorted({i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"})
with solver_threads():
    inside = sorted({i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"})
print(json.dumps({"setting": blas_threads(), "outside": outside, "inside": inside}))
"""


def _child(env_extra: dict) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in (*threads.USER_VARIABLES,
                                                            "NARROWGAP_BLAS_THREADS")}
    env.update(env_extra)
    out = subprocess.run([sys.executable, "-c", CHILD], env=env, capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _blas_counts() -> set[int]:
    return {i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"}


@pytest.fixture
def restore_setting():
    saved = threads._STATE["threads"]  # noqa: SLF001 -- the module's own state, restored
    yield
    threads._STATE["threads"] = saved  # noqa: SLF001


def test_default_environment_runs_solvers_on_one_thread():
    r = _child({})
    assert r["setting"] == 1
    assert r["inside"] == [1]


def test_user_thread_variable_is_respected():
    r = _child({"OPENBLAS_NUM_THREADS": "2", "OMP_NUM_THREADS": "2"})
    assert r["setting"] is None
    assert r["inside"] == r["outside"] == [2]


def test_package_variable_sets_the_threads():
    assert _child({"NARROWGAP_BLAS_THREADS": "2"})["inside"] == [2]
    r = _child({"NARROWGAP_BLAS_THREADS": "none"})
    assert r["setting"] is None and r["inside"] == r["outside"]


def test_bad_package_variable_names_itself():
    env = {k: v for k, v in os.environ.items() if k != "NARROWGAP_BLAS_THREADS"}
    env["NARROWGAP_BLAS_THREADS"] = "zero"
    out = subprocess.run([sys.executable, "-c", CHILD], env=env, capture_output=True,
                         text=True)
    assert out.returncode != 0
    assert "NARROWGAP_BLAS_THREADS must be a whole number >= 1 or 'none', got 'zero'" \
        in out.stderr


def test_the_callers_threads_come_back_and_nesting_is_free(restore_setting):
    set_blas_threads(1)
    before = _blas_counts()
    with solver_threads():
        assert _blas_counts() == {1}
        with solver_threads():  # nested: no second limit, still one thread
            assert _blas_counts() == {1}
        assert _blas_counts() == {1}
    assert _blas_counts() == before


def test_none_leaves_the_libraries_alone(restore_setting):
    set_blas_threads(None)
    before = _blas_counts()
    with solver_threads():
        assert _blas_counts() == before
    assert blas_threads() is None


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "2"])
def test_set_blas_threads_rejects_bad_values(bad, restore_setting):
    with pytest.raises(ValueError, match=r"threads must be a whole number >= 1 or None, got"):
        set_blas_threads(bad)


@pytest.mark.parametrize("solver", ["sweep", "reduced_sweep"])
def test_sweeps_run_on_the_solver_threads(solver, restore_setting):
    """The operator's coefficient functions, called inside a sweep, see one BLAS thread."""
    import scipy.sparse as sp

    from skfem_narrowgap.solvers.harmonic import sweep
    from skfem_narrowgap.solvers.operator import DofMap, Field, SplitOperator, Term
    from skfem_narrowgap.solvers.rom import reduced_sweep

    set_blas_threads(1)
    seen = set()

    def minus_omega2(omega):
        seen.update(_blas_counts())
        return -omega * omega

    n = 6
    K = sp.diags(np.arange(1.0, n + 1) * 100.0).tocsc()
    op = SplitOperator([Term("K", K, lambda om: 1.0), Term("M", sp.identity(n, format="csc"),
                                                           minus_omega2)],
                       DofMap([Field("u", n, np.arange(n))]))
    run = {"sweep": sweep, "reduced_sweep": reduced_sweep}[solver]
    x = run(op, np.linspace(1.0, 5.0, 5), np.ones(n)).states
    np.testing.assert_allclose(x[:, 0], 1.0 / (100.0 - np.linspace(1.0, 5.0, 5) ** 2),
                               rtol=1e-8)
    assert seen == {1}


def test_public_solvers_are_limited(monkeypatch, restore_setting):
    """The solver entry points factor and solve inside the limit: every LU they build sees one
    BLAS thread (a spy on the one factorization class all of them use)."""
    from skfem import ElementQuadBFS

    from skfem_narrowgap import CoupledPanel, GapFE, Plate, PlateMaterial, rectangle_mesh
    from skfem_narrowgap.coupled.loads import PointForce
    from skfem_narrowgap.coupled.modes import coupled_modes
    from skfem_narrowgap.fe.plates.vacuum import vacuum_modes
    from skfem_narrowgap.solvers import linalg

    set_blas_threads(1)
    seen = []
    original = linalg.ScaledLU.__init__

    def spy(self, *args, **kwargs):
        seen.append(_blas_counts())
        original(self, *args, **kwargs)

    monkeypatch.setattr(linalg.ScaledLU, "__init__", spy)
    mesh = rectangle_mesh(0.3, 0.2, 3, 2)
    plate = Plate(mesh, PlateMaterial.isotropic(70e9, 0.3, 2e-3, 2700.0), ElementQuadBFS())
    panel = CoupledPanel(plate, {"perimeter": "simply_supported"}, GapFE(mesh, h0=5e-3))
    calls = {
        "coupled_modes": lambda: coupled_modes(panel, 1),
        "harmonic_response": lambda: panel.harmonic_response(
            [20.0, 30.0], PointForce((0.0, 0.0), 1.0), method="direct", fields=False),
        "vacuum_modes": lambda: vacuum_modes(plate, {"perimeter": "simply_supported"}, 2),
        "GapFE.solve": lambda: panel.gaps[0].force(100.0, 1e-3),
    }
    for name, call in calls.items():
        seen.clear()
        call()
        assert seen and all(c == {1} for c in seen), (name, seen)
