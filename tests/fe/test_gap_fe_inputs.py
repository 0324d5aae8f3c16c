"""Validity warnings of the finite element gap (fe/gap/gap_fe.py): a Knudsen number of 66 warns when
the gap is built, at the user's line, beside the narrowness warning (whose message and line
stay as they were); a gap inside the model's range is quiet.

References independent of the code under test: ``Kn = mean free path / h0`` from the gas
constants (hard-sphere kinetic theory, ``mu / p0 sqrt(pi R T / 2)``), ``g = h0 / l``.
"""

import inspect
import math
import warnings

import numpy as np
import pytest

from skfem_narrowgap._checks import ModelValidityWarning
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.physics.gas import PAPER_AIR, air

MESH = rectangle_mesh(0.49, 0.49, 4, 4)


def _line() -> int:
    """The caller's line number."""
    return inspect.currentframe().f_back.f_lineno


def _knudsen(h0, gas=PAPER_AIR):
    r = gas.specific_heat_p - gas.specific_heat_v
    return gas.viscosity / gas.mean_pressure * math.sqrt(math.pi * r * gas.temperature / 2) / h0


def _validity(caught):
    return [w for w in caught if issubclass(w.category, ModelValidityWarning)]


def test_knudsen_66_warns_at_construction_on_the_users_line():
    kn = _knudsen(1e-9)
    assert 66 < kn < 67
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        line = _line() + 1
        GapFE(MESH, h0=1e-9)
    (w,) = _validity(caught)
    assert w.filename == __file__ and w.lineno == line
    assert str(w.message).startswith(f"Knudsen number = mean free path / h0 = {kn:.3g} "
                                     "exceeds 0.01 (h0 = 1e-09 m")
    assert "free-molecular flow" in str(w.message)


def test_knudsen_at_low_pressure_and_for_a_varying_gap():
    gas = air(pressure=100.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        GapFE(MESH, h0=3e-3, gas=gas)
        GapFE(MESH, h0=lambda x, y: 3e-3 + 0.0 * x, gas=gas)
    messages = [str(w.message) for w in _validity(caught)]
    assert len(messages) == 2
    assert all(m.startswith(f"Knudsen number = mean free path / h0 = {_knudsen(3e-3, gas):.3g}")
               for m in messages)


def test_narrowness_warning_keeps_its_message_and_line_and_comes_alone():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        line = _line() + 1
        GapFE(MESH, h0=3)
    (w,) = _validity(caught)  # not a second narrowness message from the validity function
    assert (w.filename, w.lineno) == (__file__, line)
    assert str(w.message) == (
        "narrowness g = h0 / l = 6.12 exceeds 0.1 (h0 = 3.0 m, panel half-width l = 0.49 m): "
        "the gap is not narrow and the model's edge effects are not small. Is h0 in metres?")


def test_with_parameters_and_check_narrowness_warn_at_the_callers_line():
    gap = GapFE(MESH, h0=3e-3)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        line = _line() + 1
        thin = gap.with_parameters(h0=1e-9)
        again = _line() + 1
        thin.check_narrowness()
    assert [(w.filename, w.lineno) for w in _validity(caught)] == [(__file__, line),
                                                                   (__file__, again)]
    with pytest.raises(ValueError, match="stacklevel must be an integer >= 1, got 0"):
        thin.check_narrowness(stacklevel=0)


def test_a_gap_in_range_is_quiet():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gap = GapFE(MESH, h0=3e-3)
        gap.with_parameters(h0=10e-3)
    assert _validity(caught) == []
    assert np.isfinite(gap.force(2 * np.pi * 5.0, 1.0))
