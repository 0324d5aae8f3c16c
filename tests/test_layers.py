"""The package's layers (README "Layout"): each subpackage imports only from the layers it may.

Read from the source with ``ast``, so an import added in the wrong direction fails here.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "skfem_narrowgap"

#: layer -> the layers it may import (besides itself and the shared leaves ``_checks``, ``tables``)
ALLOWED = {
    "physics": set(),
    "reference": {"physics"},
    "solvers": set(),
    "fe": {"physics", "solvers"},
    "structures": {"physics", "solvers", "fe"},
    "coupled": {"physics", "solvers", "fe", "structures"},
    "io": {"physics", "solvers", "fe", "structures", "coupled"},
    "paper": {"physics", "reference", "solvers", "fe", "structures", "coupled", "io", "study"},
    "study": {"physics", "reference", "solvers", "fe", "structures", "coupled", "io"},
    "launch": {"physics", "solvers", "fe", "structures", "coupled", "io"},
}
SHARED = {"_checks", "_copying", "tables"}

#: the parts of ``fe`` (its folders and top modules) -> the parts of ``fe`` each may import
FE_PARTS = {
    "meshes": set(),
    "assembly": set(),
    "forms": set(),
    "face": {"meshes", "assembly"},
    "boundary_face": set(),
    "gap": {"meshes", "assembly", "forms"},
    "plates": {"meshes", "assembly", "forms", "face"},
    "outer_air": {"meshes", "assembly", "plates"},
}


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
    for path in sorted((PACKAGE / layer).rglob("*.py")):
        for mod in _imports(path):
            top = mod.split(".")[0]
            if top == layer or mod in SHARED or any(mod.startswith(s + ".") for s in SHARED):
                continue
            if top in ALLOWED and top not in ALLOWED[layer]:
                bad.append(f"{path.name} imports {mod}")
    assert not bad, f"{layer} may import only {sorted(ALLOWED[layer])}: {bad}"


def _readme_rows() -> list[tuple[str, set[str]]]:
    """The README's Layout table: (path cell, the names in its "may import" cell) per row."""
    rows = []
    for line in (PACKAGE.parent / "README.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 3 and cells[0].startswith("`skfem_narrowgap/"):
            rows.append((cells[0], {c.strip() for c in cells[2].split(",") if c.strip()}))
    return rows


def _readme_layers() -> dict[str, set[str]]:
    """The README's rows of layers: ``{layer: the package layers it may import}``."""
    out = {}
    for path, allowed in _readme_rows():
        if path.endswith("/`") and path.count("/") == 2:
            out[path.strip("`").split("/")[1]] = allowed & set(ALLOWED)
    return out


def test_readme_layout_agrees_with_the_layers():
    assert _readme_layers() == ALLOWED


def _fe_part(path: Path) -> str:
    rel = path.relative_to(PACKAGE / "fe").with_suffix("").parts
    return rel[0]


def test_fe_parts_import_only_what_they_may():
    """Inside ``fe``: meshes know no gap, the gap no plate, plates no outer air."""
    bad = []
    for path in sorted((PACKAGE / "fe").rglob("*.py")):
        part = _fe_part(path)
        if part == "__init__":
            continue
        assert part in FE_PARTS, f"fe/{part} is not in FE_PARTS (tests/test_layers.py)"
        for mod in _imports(path):
            if not mod.startswith("fe."):
                continue
            other = mod.split(".")[1]
            if other != part and other in FE_PARTS and other not in FE_PARTS[part]:
                bad.append(f"fe/{path.relative_to(PACKAGE / 'fe')} imports {mod}")
    assert not bad, bad


def _readme_fe_parts() -> dict[str, set[str]]:
    """The README's rows of ``fe``'s parts: ``{part: the parts of fe it may import}``."""
    out = {}
    for path, allowed in _readme_rows():
        if path.startswith("`skfem_narrowgap/fe/") and path != "`skfem_narrowgap/fe/`":
            for name in path.split(","):
                name = name.strip().strip("`").removeprefix("skfem_narrowgap/fe/")
                out[name.removesuffix("/").removesuffix(".py")] = allowed
    return out


def test_readme_layout_agrees_with_the_parts_of_fe():
    assert _readme_fe_parts() == FE_PARTS


def _graph(typing: bool = False) -> dict[str, set[str]]:
    """The package's import graph, module -> the package modules it imports at run time
    (function-level imports included; ``if TYPE_CHECKING:`` blocks with ``typing``)."""
    root = PACKAGE.parent
    mods = {}
    for p in PACKAGE.rglob("*.py"):
        parts = list(p.relative_to(root).with_suffix("").parts)
        mods[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = p
    graph = {}
    for name, p in mods.items():
        tree = ast.parse(p.read_text())
        typing_only = set() if typing else {
            id(n) for node in ast.walk(tree) if isinstance(node, ast.If)
            and getattr(node.test, "id", None) == "TYPE_CHECKING" for n in ast.walk(node)}
        here = name.split(".") if p.name == "__init__.py" else name.split(".")[:-1]
        out = set()
        for node in ast.walk(tree):
            if id(node) in typing_only or not isinstance(node, ast.ImportFrom):
                continue
            base = here[:len(here) - node.level + 1] if node.level else []
            mod = ".".join(base + ([node.module] if node.module else []))
            for a in node.names:
                full = f"{mod}.{a.name}"
                target = full if full in mods else mod
                if target in mods and target != name:
                    out.add(target)
        graph[name] = out
    return graph


@pytest.mark.parametrize("typing", [False, True], ids=["run time", "with type-only imports"])
def test_no_import_circles(typing):
    """No module imports, directly or through others, a module that imports it (package
    __init__ files, which gather their modules' names, aside), not even for type hints."""
    graph = _graph(typing)
    inits = {m for m in graph if (PACKAGE.parent / m.replace(".", "/") / "__init__.py").exists()}
    circles = []
    for start in graph:
        if start in inits:
            continue
        stack, seen = [(start, [start])], set()
        while stack:
            node, path = stack.pop()
            for nxt in graph[node] - inits:
                if nxt == start:
                    circles.append(" -> ".join(path + [start]))
                elif nxt not in seen:
                    seen.add(nxt)
                    stack.append((nxt, path + [nxt]))
    assert not circles, circles[:5]


def test_shared_leaves_import_nothing_of_the_package():
    graph = _graph()
    for leaf in ("skfem_narrowgap.tables", "skfem_narrowgap._checks", "skfem_narrowgap._copying"):
        assert graph[leaf] == set(), (leaf, graph[leaf])
