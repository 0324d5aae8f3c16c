"""Table III of Beltman et al.: eigenfrequencies of the flexible solar panel in vacuum.

The problem (section 4.4, eq. (37)): a 1.675 m x 1.25 m panel, centred at the origin, with
equivalent properties rho_p = 1122.2 kg/m^3, E_p = 4.5444e13 Pa, nu_p = 0.3, t_p = 1 mm;
simply supported on the short sides x = +-l_x, free on the long sides y = +-l_y.

The model: Kirchhoff plate, Bogner-Fox-Schmit elements on 16 x 16 (the paper's mesh size),
32 x 32 and 64 x 64 rectangles; the reference is the exact Levy solution
(``skfem_narrowgap.reference.levy``). The paper lists approximate values from Blevins and
B2000 results with 16 x 16 four-noded shells.

Run: ``python benchmarks/table3_vacuum_modes.py``.
"""

from __future__ import annotations

import os

# BLAS threads set to 1 before numpy is imported: a factorization is 2-10x slower with unset
# BLAS threads on a shared 2-core machine
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

from skfem_narrowgap.paper.table3 import table3


def _percent(value: float, reference: float) -> str:
    return f"{100.0 * (value / reference - 1.0):+.2f}%"


def main(n_elements=(16, 32, 64)) -> list[dict]:
    """Print the paper's Table III beside our FE and exact values; return the rows."""
    rows = table3(n_elements)
    fine = n_elements[-1]
    print("Table III: eigenfrequencies (Hz) of the solar panel in vacuum, SS-F-SS-F")
    print(f"{'mode':>4} {'(m, symmetry, n)':>24} {'Blevins':>8} {'B2000':>8} "
          f"{'BFS 16':>10} {f'BFS {fine}':>10} {'Levy':>10} {'Blev-Levy':>9} "
          f"{'B2000-Levy':>10} {'BFS16-Levy':>10}")
    for r in rows:
        ex = r["exact_hz"]
        print(f"{r['mode']:>4} {str(r['label']):>24} {r['blevins_hz']:8.2f} {r['b2000_hz']:8.2f} "
              f"{r['fe_hz']:10.4f} {r['fe_fine_hz']:10.4f} {ex:10.4f} "
              f"{_percent(r['blevins_hz'], ex):>9} {_percent(r['b2000_hz'], ex):>10} "
              f"{r['fe_hz'] / ex - 1.0:>+10.1e}")
    print("convergence of BFS to Levy, relative error per mesh:")
    for r in rows:
        errs = "  ".join(f"{n}x{n}: {abs(f / r['exact_hz'] - 1):.1e}"
                         for n, f in r["fe_hz_by_mesh"].items())
        print(f"  mode {r['mode']}: {errs}")
    return rows


if __name__ == "__main__":
    main()
