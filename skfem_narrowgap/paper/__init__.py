"""The paper's data, experiments, the flexible panel of section 4.4, and ``narrowgap reproduce``.

The names of the former module ``skfem_narrowgap.paper`` (the paper's data) are importable
from here.
"""

from .data import *  # noqa: F403
from .data import __all__  # noqa: F401
