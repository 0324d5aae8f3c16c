"""The package's layers (README "Layout"): each subpackage imports only from the layers it may.

Read from the source with ``ast``, so an import added in the wrong direction fails here.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "skfem_narrowgap"

#: layer -> the layers it may import (besides itself, ``_checks`` and ``io.tables``)
ALLOWED = {
    "physics": set(),
    "reference": {"physics"},
    "solvers": set(),
    "fe": {"physics", "solvers"},
    "structures": {"physics", "solvers", "fe"},
    "coupled": {"physics", "solvers", "fe", "structures"},
    "io": {"physics", "solvers", "fe", "structures", "coupled"},
    "paper": {"physics", "reference", "solvers", "fe", "structures", "coupled", "io"},
    "study": {"physics", "reference", "solvers", "fe", "structures", "coupled", "io"},
    "launch": {"physics", "solvers", "fe", "structures", "coupled", "io"},
}
SHARED = {"_checks", "io.tables"}


def _imports(path: Path) -> set[str]:
    """Package-relative dotted names imported by ``path`` (``fe.gap``, ``_checks``, ...)."""
    rel = path.relative_to(PACKAGE).with_suffix("").parts
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(rel[:-node.level])
                mod = ".".join(base + ([node.module] if node.module else []))
            elif node.module and node.module.startswith("skfem_narrowgap"):
                mod = node.module.removeprefix("skfem_narrowgap").lstrip(".")
            else:
                continue
            names = [a.name for a in node.names]
            out |= {f"{mod}.{n}".lstrip(".") if not mod or mod in ALLOWED else mod
                    for n in names}
    return out


@pytest.mark.parametrize("layer", sorted(ALLOWED))
def test_layer_imports_only_what_it_may(layer):
    bad = []
    for path in sorted((PACKAGE / layer).glob("*.py")):
        for mod in _imports(path):
            top = mod.split(".")[0]
            if top == layer or mod in SHARED or any(mod.startswith(s + ".") for s in SHARED):
                continue
            if top in ALLOWED and top not in ALLOWED[layer]:
                bad.append(f"{path.name} imports {mod}")
    assert not bad, f"{layer} may import only {sorted(ALLOWED[layer])}: {bad}"


def _readme_layers() -> dict[str, set[str]]:
    """The README's Layout table: ``{layer: the package layers it may import}``."""
    readme = PACKAGE.parent / "README.md"
    out = {}
    for line in readme.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and cells[0].startswith("`skfem_narrowgap/") and \
                cells[0].endswith("/`"):
            layer = cells[0].strip("`").split("/")[1]
            out[layer] = {c.strip() for c in cells[2].split(",")} & set(ALLOWED)
    return out


def test_readme_layout_agrees_with_the_layers():
    assert _readme_layers() == ALLOWED
