"""The error of a condition whose expression is not a boolean word (`launch.conditions` path)."""

from ar4sim.launch.errors import InvalidConditionExpressionError

__all__ = ["InvalidConditionExpressionError"]
