"""Table III (paper/table3.py): the flexible panel's vacuum modes against the exact Levy
solution, B2000 and Blevins's cylindrical-bending values."""

import numpy as np
import pytest

from skfem_narrowgap.paper.table3 import table3


def test_table3_modes_and_blevins():
    rows = table3(n_elements=(8, 16))
    assert [r["label"][:2] for r in rows] == [(1, "symmetric"), (1, "antisymmetric"),
                                              (2, "symmetric"), (2, "antisymmetric")]
    for r in rows:
        assert r["fe_fine_hz"] == pytest.approx(r["exact_hz"], rel=3e-5)
        assert r["fe_hz_by_mesh"][16] == r["fe_fine_hz"]
        assert abs(r["b2000_hz"] / r["exact_hz"] - 1) < 0.025
    # Blevins's bending modes are the cylindrical-bending values (m pi / L)^2 sqrt(D/mu)/2pi
    D = 4.5444e13 * 1e-9 / (12 * (1 - 0.3**2))
    for r, m in ((rows[0], 1), (rows[2], 2)):
        beam = (m * np.pi / 1.675) ** 2 * np.sqrt(D / 1.1222) / (2 * np.pi)
        assert r["blevins_hz"] == pytest.approx(beam, abs=0.05)  # 4 significant digits
        assert r["exact_hz"] < beam
