"""Linear algebra on matrices only (no physics, no meshes): the split-form operator, the
scaled sparse LU, frequency sweeps and nonlinear eigenvalue solvers."""
