"""`$(equals a b)`: 'true' when both sides mean the same value, else 'false'."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.substitutions.boolean_text import to_text
from ar4sim.launch.substitutions.two_operands import TwoOperandSubstitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext

_TRUE, _FALSE = ("true", "1"), ("false", "0")


def _operand(value: Any) -> list[Substitution]:
    """Return an operand as substitutions: None is '', a bool 'true'/'false', a number its text."""
    if value is None:
        return normalize_to_list_of_substitutions("")
    if isinstance(value, bool):
        return normalize_to_list_of_substitutions(to_text(value))
    if isinstance(value, (int, float)):
        return normalize_to_list_of_substitutions(str(value))
    return normalize_to_list_of_substitutions(value)


def _as_float(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def texts_mean_the_same(left: str, right: str) -> bool:
    """Compare as booleans when both are boolean words, as numbers when both are numbers.

    Numbers compare with a relative tolerance (10 equals 10 + 1e-10); nan equals nothing.
    Anything else compares as text.
    """
    words = _TRUE + _FALSE
    if left.lower() in words and right.lower() in words:
        return (left.lower() in _TRUE) == (right.lower() in _TRUE)
    left_number, right_number = _as_float(left), _as_float(right)
    if left_number is not None and right_number is not None:
        return math.isclose(left_number, right_number)
    return left == right


@expose_substitution("equals")
class EqualsSubstitution(TwoOperandSubstitution):
    """Compare the evaluated sides as booleans, numbers or else text ('1.0' equals '1').

    Either side may also be None (as ''), a bool or a number, as well as text or substitutions.
    """

    tag = "equals"
    label = "Equals"
    operand = staticmethod(_operand)

    def compare(self, context: LaunchContext) -> bool:
        """Return whether both sides, evaluated, mean the same value."""
        left = perform_substitutions(context, self.left)
        right = perform_substitutions(context, self.right)
        return texts_mean_the_same(left, right)

    def perform(self, context: LaunchContext) -> str:
        """Return 'true' or 'false'."""
        return to_text(self.compare(context))
