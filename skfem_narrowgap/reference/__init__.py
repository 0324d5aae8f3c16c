"""Exact and semi-analytical solutions: series for rigid rectangular panels, the Levy plate,
the rigid panel on springs."""
