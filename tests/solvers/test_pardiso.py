"""The optional MKL PARDISO backend (solvers/pardiso.py) against SuperLU, the default.

Both factor the same symmetrically scaled matrices; every solve, mode and sweep must agree
(to the round-off of the two factorizations, amplified by the conditioning of the problem).
CI also runs the solver-heavy test modules with ``NARROWGAP_LU=pardiso`` (``.ci/run``).
SI units, exp(i omega t).
"""

from __future__ import annotations

import platform

import numpy as np
import pytest
import scipy.sparse as sp

from skfem_narrowgap import (
    CoupledPanel,
    GapFE,
    Plate,
    PlateMaterial,
    PointForce,
    coupled_modes,
    rectangle_mesh,
)
from skfem_narrowgap.solvers import linalg
from skfem_narrowgap.solvers.linalg import ScaledLU, lu_backend, set_lu_backend
from skfem_narrowgap.solvers.pardiso import PardisoFactor, backend_from_environment

if platform.machine().lower() not in ("x86_64", "amd64"):  # no mkl wheel for this machine
    pytest.skip(f"MKL is not built for {platform.machine()}", allow_module_level=True)


@pytest.fixture
def backend():
    """Run a block of code with a given backend, restoring the previous one."""
    previous = lu_backend()

    def use(name):
        set_lu_backend(name)

    yield use
    set_lu_backend(previous)


def _matrix(n, symmetric, complex_, seed=0):
    rng = np.random.default_rng(seed)
    A = sp.random(n, n, density=0.05, random_state=rng)
    if complex_:
        A = A + 1j * sp.random(n, n, density=0.05, random_state=rng)
    scale = 10.0 ** rng.uniform(-3, 3, n)  # unknowns of very different scales
    A = sp.diags(scale) @ (A + 4 * sp.eye(n)) @ sp.diags(scale)
    if symmetric:  # symmetric to round-off, as an assembled symmetric form is
        A = (A + A.T).multiply(0.5 + 1e-15 * rng.random((n, n)))
    return sp.csc_matrix(A)


@pytest.mark.parametrize("symmetric", [True, False])
@pytest.mark.parametrize("complex_", [True, False])
def test_solves_equal_superlu(backend, symmetric, complex_):
    A = _matrix(200, symmetric, complex_)
    b = np.random.default_rng(1).standard_normal((200, 3))
    backend("superlu")
    ref = ScaledLU(A)
    backend("pardiso")
    lu = ScaledLU(A)
    assert isinstance(lu.lu, PardisoFactor) and lu.lu.symmetric == symmetric
    assert lu.fill > 0
    for trans in ("N", "T"):
        x, x_ref = lu.solve(b, trans=trans), ref.solve(b, trans=trans)
        assert np.linalg.norm(x - x_ref) <= 1e-10 * np.linalg.norm(x_ref)
        op = A if trans == "N" else A.T
        assert np.linalg.norm(op @ x - b) <= 1e-10 * np.linalg.norm(b) * abs(A).max()
    x1 = lu.solve(b[:, 0])
    assert x1.shape == (200,) and np.allclose(x1, ref.solve(b[:, 0]), rtol=1e-10, atol=0)


def _panel():
    mesh = rectangle_mesh(0.8375, 0.625, 8, 8)
    plate = Plate(mesh, PlateMaterial.isotropic(E=4.5444e13, nu=0.3, thickness=1e-3,
                                                density=1122.2))
    return CoupledPanel(plate, {"left": "simply_supported", "right": "simply_supported"},
                        GapFE(mesh, h0=10e-3, open=("perimeter",)))


def test_modes_and_sweep_equal_superlu(backend):
    """The flexible panel of section 4.4 on 8 x 8 elements: two complex modes and a
    reduced sweep with each backend."""
    results = {}
    for name in ("superlu", "pardiso"):
        backend(name)
        panel = _panel()
        modes = coupled_modes(panel, 2)
        h = panel.harmonic_response(np.linspace(2.0, 30.0, 40), PointForce((0.3, 0.2)),
                                    plate_points=[(0.3, 0.2)], fields=False)
        results[name] = (modes.omega, h.transfer()[:, 0])
    om, tf = results["pardiso"]
    om_ref, tf_ref = results["superlu"]
    np.testing.assert_allclose(om, om_ref, rtol=1e-9)
    assert np.max(np.abs(tf - tf_ref)) <= 1e-7 * np.max(np.abs(tf_ref))


def test_bad_backend_names(backend, monkeypatch):
    with pytest.raises(ValueError, match="name must be 'superlu' or 'pardiso', got 'umfpack'"):
        set_lu_backend("umfpack")
    monkeypatch.setenv("NARROWGAP_LU", "mumps")
    with pytest.raises(ValueError, match="NARROWGAP_LU must be 'superlu' or 'pardiso', got"):
        backend_from_environment()
    assert linalg.lu_backend() in ("superlu", "pardiso")


def test_a_factorization_does_not_pickle_or_copy(backend):
    """A PARDISO factorization is a handle of this process's memory (as SuperLU's is)."""
    import copy
    import pickle

    backend("pardiso")
    lu = ScaledLU(_matrix(30, True, True))
    for attempt in (pickle.dumps, copy.copy, copy.deepcopy):
        with pytest.raises(TypeError, match="cannot pickle or copy a PARDISO factorization"):
            attempt(lu.lu)
