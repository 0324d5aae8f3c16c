"""Requests of coupled_modes that could run for minutes: they answer, or refuse at once.

References: the default request's roots (a second, independent run of the search with
another reduction size must land on the same roots) and the discretization's own highest
vacuum frequency (scipy's eigsh on the plate matrices).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse.linalg import eigsh

from skfem_narrowgap import coupled_modes


@pytest.fixture(scope="module")
def panel(paper_panel):
    return paper_panel(10e-3, 8)


def test_a_small_reduction_gives_the_same_root(panel):
    one = coupled_modes(panel, 1, n_vacuum=1)
    ref = coupled_modes(panel, 1)
    assert one.omega[0] == pytest.approx(ref.omega[0], rel=1e-9)


@pytest.mark.slow
def test_many_modes_report_progress_per_mode(panel):
    seen = []
    modes = coupled_modes(panel, 40, progress=lambda i, n, f: seen.append((i, n, f)))
    assert len(modes) == 40 and np.all(np.diff(modes.frequency_hz) >= 0)
    assert [s[0] for s in seen] == list(range(1, 41)) and all(s[1] == 40 for s in seen)
    assert np.all(modes.residual < 1e-10)


def test_target_above_the_discretization_is_refused(panel):
    free = panel.free[0]
    K = panel.stiffness_matrices[0][free][:, free]
    M = panel.mass_matrices[0][free][:, free]
    top = np.sqrt(eigsh(K.tocsc(), k=1, M=M.tocsc(), which="LA")[0][0]) / (2 * np.pi)
    with pytest.raises(ValueError, match=r"target_hz = 1e\+09 Hz is above the highest "):
        coupled_modes(panel, 1, target_hz=1e9)
    assert top < 1e9
