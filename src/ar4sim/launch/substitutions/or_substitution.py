"""`$(or a b)`: the boolean or of two boolean words."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.substitutions.boolean_text import to_bool, to_text
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_substitution("or")
class OrSubstitution(Substitution):
    """'true' or 'false': the or of both operands, each of which must be a boolean word."""

    def __init__(self, left: SomeSubstitutionsType, right: SomeSubstitutionsType) -> None:
        super().__init__()
        self.__left = normalize_to_list_of_substitutions(left)
        self.__right = normalize_to_list_of_substitutions(right)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> OrSubstitution:
        """Build from `$(or a b)`."""
        if len(data) != 2:
            raise ValueError("$(or) takes exactly two operands")
        return cls(list(data[0]), list(data[1]))

    @property
    def left(self) -> list[Substitution]:
        """Return the left operand, as substitutions."""
        return self.__left

    @property
    def right(self) -> list[Substitution]:
        """Return the right operand, as substitutions."""
        return self.__right

    def describe(self) -> str:
        """Return `Or(a, b)`."""
        left, right = describe_substitutions(self.__left), describe_substitutions(self.__right)
        return f"Or({left}, {right})"

    def perform(self, context: LaunchContext) -> str:
        """Return the or of both operands."""
        left = to_bool(perform_substitutions(context, self.__left), "$(or) left operand")
        right = to_bool(perform_substitutions(context, self.__right), "$(or) right operand")
        return to_text(left or right)
