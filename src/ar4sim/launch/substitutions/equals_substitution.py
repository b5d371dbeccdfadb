"""`$(equals a b)`: 'true' when both sides mean the same value, else 'false'."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.substitutions.boolean_text import to_text
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


def _meaning(text: str) -> object:
    word = text.strip().lower()
    if word in ("true", "false"):
        return word == "true"
    try:
        number = float(text)
    except ValueError:
        return text
    return number if not math.isnan(number) else text


@expose_substitution("equals")
class EqualsSubstitution(Substitution):
    """Compare the evaluated sides as booleans, numbers or else text ('1.0' equals '1')."""

    def __init__(self, left: SomeSubstitutionsType, right: SomeSubstitutionsType) -> None:
        super().__init__()
        self.__left = normalize_to_list_of_substitutions(left)
        self.__right = normalize_to_list_of_substitutions(right)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> EqualsSubstitution:
        """Build from `$(equals a b)`."""
        if len(data) != 2:
            raise ValueError("$(equals) takes exactly two operands")
        return cls(list(data[0]), list(data[1]))

    def describe(self) -> str:
        """Return `Equals(a, b)`."""
        left, right = describe_substitutions(self.__left), describe_substitutions(self.__right)
        return f"Equals({left}, {right})"

    def perform(self, context: LaunchContext) -> str:
        """Return 'true' or 'false'."""
        left = _meaning(perform_substitutions(context, self.__left))
        right = _meaning(perform_substitutions(context, self.__right))
        if isinstance(left, bool) != isinstance(right, bool):
            return to_text(False)
        return to_text(left == right)
