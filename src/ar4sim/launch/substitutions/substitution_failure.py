"""The error a substitution raises when it cannot be evaluated (`launch.substitutions` path)."""

from ar4sim.launch.errors import SubstitutionFailure

__all__ = ["SubstitutionFailure"]
