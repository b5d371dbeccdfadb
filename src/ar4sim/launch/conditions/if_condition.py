"""A condition that holds when its expression evaluates to true or 1."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.condition import Condition
from ar4sim.launch.errors import InvalidConditionExpressionError
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.truth import parse_truth

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType
    from ar4sim.launch.substitution import Substitution


def evaluate_condition_expression(
    context: LaunchContext, expression: list[Substitution], what: str
) -> bool:
    """Return the boolean the evaluated `expression` spells; raise for any other word."""
    text = perform_substitutions(context, expression)
    try:
        return parse_truth(text, what)
    except ValueError as exc:
        raise InvalidConditionExpressionError(str(exc)) from exc


class IfCondition(Condition):
    """Holds when `predicate_expression` evaluates to 'true' or '1' (any case)."""

    def __init__(self, predicate_expression: SomeSubstitutionsType) -> None:
        super().__init__()
        self._expression = normalize_to_list_of_substitutions(predicate_expression)

    def describe(self) -> str:
        """Return `IfCondition(expr)`."""
        return f"IfCondition({describe_substitutions(self._expression)})"

    def evaluate(self, context: LaunchContext) -> bool:
        """Return whether the expression is true."""
        return evaluate_condition_expression(context, self._expression, "IfCondition")
