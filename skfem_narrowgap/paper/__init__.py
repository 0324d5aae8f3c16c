"""The paper as a client of the package: its data (:mod:`~skfem_narrowgap.paper.data`), the
experiments, the flexible panel of section 4.4, and ``narrowgap reproduce``."""
