"""The API reference (docs/api.rst) is one page per module, grouped by layer, with short sidebar
names, and the pages do not scroll sideways: checked on the sources Sphinx builds from (the
build itself runs in CI: ``sphinx-build -W -b html docs docs/_build/html``).

References independent of the docs: the modules are imported here; the page titles follow
from the template's rule (the module name without ``skfem_narrowgap.``).
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"
PACKAGE = Path(__file__).resolve().parents[1] / "skfem_narrowgap"
#: Modules without a page of their own: the command line (the README documents it) and the
#: mesh errors (documented where fe.meshes exports them).
NO_PAGE = {"skfem_narrowgap.cli", "skfem_narrowgap.fe.meshes.errors"}
API = (DOCS / "api.rst").read_text()


def _autosummary_blocks() -> list[tuple[list[str], list[str]]]:
    """(options, modules) of every ``.. autosummary::`` directive of api.rst."""
    blocks = []
    for body in re.findall(r"^\.\. autosummary::\n((?:   .*\n|\n)+)", API, flags=re.M):
        lines = [line.strip() for line in body.splitlines() if line.strip()]
        blocks.append(([x for x in lines if x.startswith(":")],
                       [x.lstrip("~") for x in lines if not x.startswith(":")]))
    return blocks


def test_every_module_has_a_page_of_its_own():
    blocks = _autosummary_blocks()
    assert len(blocks) >= 10  # one list per layer
    modules = [m for _, ms in blocks for m in ms]
    assert len(modules) == len(set(modules)) > 90
    for options, _ in blocks:
        assert ":toctree: api" in options  # each module on its page docs/api/<module>.rst
    for name in modules:
        assert name.startswith("skfem_narrowgap.")
        importlib.import_module(name)
    # no module documented inline on the overview page any more
    assert ".. automodule::" not in API and ".. api-modules::" not in API


def test_module_pages_have_short_titles_and_the_sidebar_lists_them():
    template = (DOCS / "_templates" / "autosummary" / "module.rst").read_text()
    title = template.splitlines()[0]
    assert 'replace("skfem_narrowgap.", "")' in title and ".. automodule:: {{ fullname }}" \
        in template
    longest = max((m for _, ms in _autosummary_blocks() for m in ms), key=len)
    assert len(longest.removeprefix("skfem_narrowgap.")) <= 26  # fits the 240 px sidebar
    navigation = (DOCS / "_templates" / "navigation.html").read_text()
    assert "maxdepth=3" in navigation  # layer -> module in the sidebar


def test_pages_wrap_instead_of_scrolling_sideways():
    conf = (DOCS / "conf.py").read_text()
    assert '"sphinx.ext.autosummary"' in conf and "autosummary_generate = True" in conf
    assert re.search(r"^maximum_signature_line_length = \d+$", conf, flags=re.M)
    assert 'html_css_files = ["custom.css"]' in conf and '"page_width": "1140px"' in conf
    css = (DOCS / "_static" / "custom.css").read_text()
    pre = re.search(r"pre \{([^}]*)\}", css).group(1)
    assert "white-space: pre-wrap" in pre and "overflow-wrap: anywhere" in pre


def test_every_public_module_is_listed():
    """A new module is one more line in api.rst: every module file of the package but the
    private ones (``_checks.py``) and the packages' ``__init__.py`` (except fe.meshes, whose
    names are its public place) has its page."""
    listed = {m for _, ms in _autosummary_blocks() for m in ms}
    modules = {"skfem_narrowgap." + ".".join(p.relative_to(PACKAGE).with_suffix("").parts)
               for p in PACKAGE.rglob("*.py")
               if p.name != "__init__.py" and not p.name.startswith("_")}
    missing = sorted(modules - listed - NO_PAGE)
    assert not missing, f"add these modules to docs/api.rst: {missing}"
