"""BLAS threads inside the package's solvers: one by default, whatever the machine is doing.

The solvers spend their time in sparse LU factorizations and solves and in many small dense
products and decompositions (reduced bases, modal projections, Arnoldi steps), where BLAS
threads gain little and lose a great deal: OpenBLAS's threads wait for work by spinning, so
with another program busy on a core every small kernel waits for a time slice. Measured on
2 cores (``benchmarks/blas_threads.py``), 3 coupled modes of the 24 x 24 flexible panel take
0.25 s with one BLAS thread and 4-16 s with the default two while another process computes.
The package therefore runs its solvers with one BLAS thread (a :func:`solver_threads` block
in each public solver call -- a block, not a decorator, which would add a frame and move every
warning's ``stacklevel``; the limit is lifted when the call returns, so the caller's own numpy
code keeps its threads), unless told otherwise:

* ``NARROWGAP_BLAS_THREADS=N`` in the environment, or :func:`set_blas_threads` (``N``
  threads; ``None``: leave the BLAS libraries alone);
* a thread count the user set for the BLAS libraries themselves (``OMP_NUM_THREADS``,
  ``OPENBLAS_NUM_THREADS``, ``MKL_NUM_THREADS``, ``BLIS_NUM_THREADS``) is respected: the
  package then changes nothing.

The limit uses :mod:`threadpoolctl` (the library scikit-learn and joblib use for the same job),
which finds every BLAS library loaded in the process (numpy's, scipy's, MKL).
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["DEFAULT_BLAS_THREADS", "REFRESH_S", "USER_VARIABLES", "blas_threads",
           "refresh_libraries", "set_blas_threads", "solver_threads"]

#: BLAS threads inside a solver call unless the environment says otherwise.
DEFAULT_BLAS_THREADS = 1

#: The environment variables by which a user sets the BLAS libraries' threads directly.
USER_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                  "BLIS_NUM_THREADS")

_UNSET = object()
_STATE: dict = {"threads": _UNSET, "controller": None, "modules": 0, "when": 0.0}
_LOCAL = threading.local()

def _parse(value: str) -> int | None:
    text = value.strip().lower()
    if text in ("", "none", "default"):
        return None
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise ValueError(f"NARROWGAP_BLAS_THREADS must be a whole number >= 1 or 'none', got "
                         f"{value!r}")
    return n


def _from_environment() -> int | None:
    if "NARROWGAP_BLAS_THREADS" in os.environ:
        return _parse(os.environ["NARROWGAP_BLAS_THREADS"])
    if any(os.environ.get(name, "").strip() for name in USER_VARIABLES):
        return None
    return DEFAULT_BLAS_THREADS


def blas_threads() -> int | None:
    """The BLAS threads the package's solvers run with (``None``: the libraries' own)."""
    if _STATE["threads"] is _UNSET:
        _STATE["threads"] = _from_environment()
    return _STATE["threads"]


def set_blas_threads(threads: int | None) -> None:
    """Set the BLAS threads of the package's solver calls.

    Parameters
    ----------
    threads : int or None
        Threads (>= 1) while a solver runs; ``None`` leaves the BLAS libraries' own setting
        (e.g. to use every core for one large dense problem on an otherwise idle machine).
    """
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int)
                                or threads < 1):
        raise ValueError(f"threads must be a whole number >= 1 or None, got {threads!r}")
    _STATE["threads"] = threads


#: Seconds after which the list of loaded BLAS libraries is looked up again.
REFRESH_S = 1.0


def _controller():
    """The BLAS libraries loaded in the process, looked up again after new imports or
    :data:`REFRESH_S` (a library loaded later -- scipy's own OpenBLAS with ``scipy.linalg``,
    MKL loaded by PARDISO through ctypes -- would otherwise escape the limit). A look-up
    costs about 2 ms, a limit with the list at hand 20 us."""
    now = time.monotonic()
    if (_STATE["controller"] is None or _STATE["modules"] != len(sys.modules)
            or now - _STATE["when"] > REFRESH_S):
        from threadpoolctl import ThreadpoolController

        _STATE["controller"] = ThreadpoolController()
        _STATE["modules"], _STATE["when"] = len(sys.modules), now
    return _STATE["controller"]


def refresh_libraries() -> None:
    """Look the loaded BLAS libraries up again at the next solver call (after loading one
    through ``ctypes``, as the PARDISO backend loads MKL)."""
    _STATE["controller"] = None


@contextmanager
def solver_threads() -> Iterator[None]:
    """Run the block with :func:`blas_threads` BLAS threads; nested blocks cost nothing."""
    threads = blas_threads()
    depth = getattr(_LOCAL, "depth", 0)
    if threads is None or depth:
        _LOCAL.depth = depth + 1
        try:
            yield
        finally:
            _LOCAL.depth = depth
        return
    _LOCAL.depth = 1
    try:
        with _controller().limit(limits=threads, user_api="blas"):
            yield
    finally:
        _LOCAL.depth = 0
