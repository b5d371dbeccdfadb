"""A condition that holds when its expression evaluates to false or 0."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.condition import Condition
from ar4sim.launch.conditions.evaluate_condition_expression_impl import (
    evaluate_condition_expression,
)
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class UnlessCondition(Condition):
    """Holds when `predicate_expression` evaluates to 'false' or '0' (any case)."""

    def __init__(self, predicate_expression: SomeSubstitutionsType) -> None:
        super().__init__()
        self._expression = normalize_to_list_of_substitutions(predicate_expression)

    def describe(self) -> str:
        """Return `UnlessCondition(expr)`."""
        return f"UnlessCondition({describe_substitutions(self._expression)})"

    def evaluate(self, context: LaunchContext) -> bool:
        """Return whether the expression is false."""
        return not evaluate_condition_expression(context, self._expression, "UnlessCondition")
