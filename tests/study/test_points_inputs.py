"""Study sizes: a grid, a list of points or a Study larger than the size limit is refused
before any point is built, with a message naming the size, the limit and the override
(``NARROWGAP_MAX_SIZE``)."""

from __future__ import annotations

import pytest

from skfem_narrowgap._checks import SizeLimitError, max_size
from skfem_narrowgap.study import Modes, Study, grid, point_list, zipped


def test_a_billion_point_grid_is_refused_before_it_is_built():
    with pytest.raises(SizeLimitError, match=r"grid \(1000 values of a x 1000 values of b x "
                                             r"1000 values of c\) gives 1,000,000,000 "
                                             r"points, more than the limit of 100,000 .*"
                                             r"NARROWGAP_MAX_SIZE=1000000000"):
        grid(a=range(1000), b=range(1000), c=range(1000))
    with pytest.raises(SizeLimitError, match="axis 'a' gives 1,000,000,000,000 values"):
        grid(a=range(10**12))
    with pytest.raises(SizeLimitError, match="axis 'x'"):
        zipped(x=range(10**6))


def test_the_limit_is_overridden_by_the_environment(monkeypatch):
    assert max_size() == 100_000
    monkeypatch.setenv("NARROWGAP_MAX_SIZE", "10")
    with pytest.raises(SizeLimitError, match="12 points, more than the limit of 10"):
        grid(a=range(3), b=range(4))
    with pytest.raises(SizeLimitError, match="point_list gives 11 points"):
        point_list([{"a": i} for i in range(11)])
    with pytest.raises(SizeLimitError, match="Study points gives 11 points"):
        Study(dict, [{"a": i} for i in range(11)], Modes(1))
    monkeypatch.setenv("NARROWGAP_MAX_SIZE", "1e6")
    assert len(grid(a=range(1000), b=range(20))) == 20_000
    monkeypatch.setenv("NARROWGAP_MAX_SIZE", "lots")
    with pytest.raises(ValueError, match="NARROWGAP_MAX_SIZE must be a whole number >= 1, "
                                         "got 'lots'"):
        grid(a=[1])


def test_tasks_refuse_sizes_beyond_the_limit():
    from skfem_narrowgap import PointForce
    from skfem_narrowgap.study import Harmonic

    with pytest.raises(SizeLimitError, match="Modes.n_modes gives 1,000,000 modes"):
        Modes(n_modes=10**6)
    with pytest.raises(SizeLimitError, match="Harmonic.frequency_hz gives 200,000 frequencies"):
        Harmonic([1.0 + i for i in range(200_000)], PointForce((0.0, 0.0)))
