"""The public face: every name of the package's table imports, the static imports for type
checkers list the same names from the same modules, and each subpackage exports its names."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

import skfem_narrowgap

INIT = Path(skfem_narrowgap.__file__)


def _static_imports() -> dict[str, str]:
    """``{name: module}`` of the ``if TYPE_CHECKING:`` block of the package's __init__."""
    out = {}
    for node in ast.walk(ast.parse(INIT.read_text())):
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            for imp in node.body:
                out.update({a.name: imp.module for a in imp.names})
    return out


def test_type_checking_imports_match_the_table():
    assert _static_imports() == skfem_narrowgap._EXPORTS  # noqa: SLF001


@pytest.mark.parametrize("name", sorted(skfem_narrowgap._EXPORTS))  # noqa: SLF001
def test_every_public_name_imports(name):
    assert getattr(skfem_narrowgap, name) is not None


@pytest.mark.parametrize("package", ["physics", "solvers", "fe", "structures", "coupled"])
def test_subpackages_export_their_names(package):
    mod = importlib.import_module(f"skfem_narrowgap.{package}")
    assert mod.__all__, package
    for name in mod.__all__:
        assert hasattr(mod, name), f"skfem_narrowgap.{package} lacks {name}"


def test_typed_marker_ships():
    assert (INIT.parent / "py.typed").exists()
