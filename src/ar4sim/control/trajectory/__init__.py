"""Joint trajectories: points, spline sampling, tolerances, validation (seconds, SI units)."""
