"""Fixtures shared by the test suite.

The paper's flexible panel of section 4.4 (eq. 37), built from the package's public API with
the paper's numbers (``paper_panels.py``), so that the tests of the core layers need nothing of
:mod:`skfem_narrowgap.paper` but its data table:

* ``paper_panel(h0, n_elements=16, *, model="viscothermal", gas=PAPER_AIR,
  gap_elements=None)``: the coupled panel and gap for a gap width h0 (m), a new one per call;
* ``panel_material``: its plate material (``PlateMaterial``);
* ``panel_supports``: its supports, ``{"left": "simply_supported", "right":
  "simply_supported"}`` (one dict for the session: do not change it);
* ``panel_mass``: its mass, kg.

``read_csv`` reads a table written by the package back: its header and its numbers.
"""

from __future__ import annotations

import csv

import numpy as np
import paper_panels
import pytest


@pytest.fixture(scope="session")
def paper_panel():
    """Build the flexible panel of section 4.4 over its gap: ``paper_panel(h0, n_elements=16,
    *, model="viscothermal", gas=PAPER_AIR, gap_elements=None)`` (h0 in m)."""
    return paper_panels.panel


@pytest.fixture(scope="session")
def panel_material():
    """The equivalent homogeneous plate of eq. (37)."""
    return paper_panels.material()


@pytest.fixture(scope="session")
def panel_supports():
    """The supports of the panel: the short sides simply supported, the long sides free."""
    return paper_panels.SUPPORTS


@pytest.fixture(scope="session")
def panel_mass():
    """The mass of the panel, kg (2.3496 kg)."""
    return paper_panels.mass()


@pytest.fixture(scope="session")
def read_csv():
    """Read a CSV table back: ``read_csv(path)`` gives its header (list of str) and its numbers
    (2-D array, one row per line)."""

    def read(path):
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
        return rows[0], np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)

    return read
