"""The module paths of version 0.1 (``skfem_narrowgap.gap``, ``skfem_narrowgap.eigen``, ...),
kept importable: each old path is the module of the new layout, not a copy of it.

``import skfem_narrowgap.gap`` and ``from skfem_narrowgap.gap import GapFE`` give
:mod:`skfem_narrowgap.fe.gap` itself (same objects, so ``isinstance`` checks hold), with a
:class:`DeprecationWarning` naming the new path.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import warnings

#: old module name -> new module path, relative to the package
OLD_PATHS = {
    "gas": "physics.gas",
    "narrow_gap": "physics.narrow_gap",
    "parameters": "physics.parameters",
    "profiles": "physics.profiles",
    "analytical": "reference.analytical",
    "levy": "reference.levy",
    "rigid": "reference.rigid",
    "mesh": "fe.mesh",
    "forms": "fe.forms",
    "gap": "fe.gap",
    "plate": "fe.plate",
    "rigid_fe": "fe.rigid_fe",
    "eigen": "coupled.modes",
    "export": "io.export",
    "experiments": "paper.experiments",
    "flexible_panel": "paper.flexible_panel",
    "reproduce": "paper.reproduce",
}


class _Loader(importlib.abc.Loader):
    def __init__(self, target: str):
        self.target = target

    def create_module(self, spec):
        module = importlib.import_module(self.target)
        self.own_spec = module.__spec__
        return module

    def exec_module(self, module) -> None:
        # the target module is executed already; the import system has just set its
        # __spec__ to the old path's: give it back its own
        module.__spec__ = self.own_spec


class _OldPathFinder(importlib.abc.MetaPathFinder):
    """Finds ``<package>.<old name>`` and hands back the module of the new layout."""

    def __init__(self, package: str):
        self.package = package

    def find_spec(self, fullname, path=None, target=None):
        head, _, name = fullname.rpartition(".")
        if head != self.package or name not in OLD_PATHS:
            return None
        new = f"{self.package}.{OLD_PATHS[name]}"
        warnings.warn(f"{fullname} is now {new}; the old path will be removed in a later "
                      "version (the names imported from the package itself stay)",
                      DeprecationWarning, stacklevel=2)
        return importlib.util.spec_from_loader(fullname, _Loader(new))


def install(package: str) -> None:
    """Make the old module paths of ``package`` importable (once)."""
    if not any(isinstance(f, _OldPathFinder) and f.package == package for f in sys.meta_path):
        sys.meta_path.append(_OldPathFinder(package))
