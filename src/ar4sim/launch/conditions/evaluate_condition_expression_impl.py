"""Evaluate a condition's expression to True or False: the words IfCondition accepts."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.errors import InvalidConditionExpressionError
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import describe_substitutions
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions
from ar4sim.launch.utilities.truth import FALSE_WORDS, TRUE_WORDS, parse_truth

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.substitution import Substitution

VALID_TRUE_EXPRESSIONS = list(TRUE_WORDS)
VALID_FALSE_EXPRESSIONS = list(FALSE_WORDS)


def evaluate_condition_expression(
    context: LaunchContext, expression: list[Substitution], what: str = "condition"
) -> bool:
    """Return the boolean the evaluated `expression` spells: true/1 or false/0, any case.

    Anything else, the empty text included, raises InvalidConditionExpressionError naming
    `what`, the text and the substitutions it came from.
    """
    text = perform_substitutions(context, expression)
    try:
        return parse_truth(text, what)
    except ValueError as exc:
        raise InvalidConditionExpressionError(
            f"{exc}; expanded from {describe_substitutions(expression) or 'nothing'}"
        ) from None
