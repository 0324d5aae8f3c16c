"""Study files: a TOML file describing a panel, the parameters to sweep and what to compute.

* :mod:`~skfem_narrowgap.study.files.read`: :func:`read_study` reads and checks a file into
  a :class:`~skfem_narrowgap.study.run.Study`;
* :mod:`~skfem_narrowgap.study.files.keys`: the keys of every section and the checks of their
  values;
* :mod:`~skfem_narrowgap.study.files.compute`: the ``[compute]`` table as a task;
* :mod:`~skfem_narrowgap.study.files.builder`: :class:`PanelBuilder`, the model the file
  describes, built per point.

SI units (the unit in each key's name), time dependence ``exp(i omega t)``.
"""

from .builder import PanelBuilder
from .keys import StudyFileError
from .read import StudyFile, read_study

__all__ = ["PanelBuilder", "StudyFile", "StudyFileError", "read_study"]
