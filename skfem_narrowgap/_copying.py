"""The shallow copy of the package's model objects, whose pickled state drops their caches."""

from __future__ import annotations

__all__ = ["SharedCopy"]


class SharedCopy:
    """``copy.copy`` shares everything, caches included: without this, ``copy.copy`` would
    go through the class's ``__getstate__``, which drops the caches for pickling."""

    def __copy__(self):
        other = type(self).__new__(type(self))
        other.__dict__.update(self.__dict__)
        return other
