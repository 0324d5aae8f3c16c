"""The guide page "Your own structure" (docs/structures.rst): its examples run as doctests
(as Sphinx's doctest builder runs them in CI, with the same global set-up)."""

from __future__ import annotations

import doctest
from pathlib import Path

import numpy as np

PAGE = Path(__file__).resolve().parents[1] / "docs" / "structures.rst"


def test_structures_page_examples_run():
    result = doctest.testfile(str(PAGE), module_relative=False, globs={"np": np},
                              optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0
    assert result.failed == 0
