"""Assembly speed of the gap forms against scikit-fem's own Poisson assembly, 1e3..1e6 DOFs.

The question: what does the narrow gap cost on top of a plain scalar problem? A frequency
sweep of a uniform gap needs, once, everything :class:`skfem_narrowgap.fe.gap.gap_fe.GapFE` builds:
the basis, the stiffness K = int grad P . grad v and mass M = int P v, the three rigid-body
load vectors int (1, x, y) v, the open (Dirichlet) DOFs and the free-free blocks of K and M.
Per frequency only ``h0 B K_ff - omega^2 h0 rho0 / (n p0) M_ff`` is formed (two sparse
scalings and a sum, the "combine" column), then factorized (not timed: the solver's cost).

The reference is ``Basis(mesh, ElementTriP1())`` plus ``asm(skfem.models.poisson.laplace,
basis)`` on the same mesh: one bilinear form. The ratio gap / Poisson is the price of the
second matrix, the load vectors and the sub-matrix extraction; it should stay a small,
size-independent factor (both are O(N)).

Mesh: the 0.98 m x 0.98 m panel of the experiments, P1 triangles, (n + 1)^2 = N vertices,
all four edges open; the mesh's facet topology (which scikit-fem builds lazily, 3 s at 1e6
DOFs) is built before the clocks start. Times are the best of three runs (one run at 1e6
DOFs, about 2 GB). Run: ``python benchmarks/assembly_speed.py [max_dofs]``.
"""

from __future__ import annotations

import os

# BLAS threads set to 1 before numpy is imported: a factorization is 2-10x slower with unset
# BLAS threads on a shared 2-core machine
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

import sys
import time

import numpy as np
from skfem import Basis, ElementTriP1, asm
from skfem.models.poisson import laplace

from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh

SIZES = (1_000, 10_000, 100_000, 1_000_000)
LX = LY = 0.49  # m
H0 = 3e-3  # m
OMEGA = 2 * np.pi * 20.0  # rad/s


def best_time(fn, repeats: int) -> tuple[float, object]:
    """Smallest wall-clock time of ``repeats`` calls of ``fn`` (s), and the last result."""
    best, out = np.inf, None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def poisson(mesh):
    basis = Basis(mesh, ElementTriP1())
    return asm(laplace, basis)


def gap_forms(mesh):
    return GapFE(mesh, ElementTriP1(), h0=H0, open="perimeter")


def main(max_dofs: int = SIZES[-1]) -> list[tuple]:
    rows = []
    print(__doc__.split("\n\n")[0])
    print(f"{'DOFs':>9} {'elements':>9} {'Poisson (s)':>12} {'gap (s)':>9} "
          f"{'ratio':>6} {'combine (s)':>12}")
    for target in SIZES:
        if target > max_dofs:
            break
        n = int(round(np.sqrt(target))) - 1
        mesh = rectangle_mesh(LX, LY, n, n, kind="tri")
        mesh.boundary_facets()  # mesh topology (facets, built lazily once): not assembly
        repeats = 3 if target < 1_000_000 else 1
        t_poisson, _ = best_time(lambda m=mesh: poisson(m), repeats)
        t_gap, gap = best_time(lambda m=mesh: gap_forms(m), repeats)
        op = gap.operator()
        t_combine, _ = best_time(lambda o=op: o.matrix(complex(OMEGA)), repeats)
        rows.append((gap.basis.N, mesh.nelements, t_poisson, t_gap, t_gap / t_poisson,
                     t_combine))
        print(f"{gap.basis.N:>9d} {mesh.nelements:>9d} {t_poisson:>12.4f} {t_gap:>9.4f} "
              f"{t_gap / t_poisson:>6.2f} {t_combine:>12.4f}", flush=True)
        del gap, mesh
    return rows


if __name__ == "__main__":
    main(int(float(sys.argv[1])) if len(sys.argv) > 1 else SIZES[-1])
