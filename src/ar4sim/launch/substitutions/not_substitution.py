"""`$(not value)`: the boolean negation of a boolean word."""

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


@expose_substitution("not")
class NotSubstitution(Substitution):
    """'true' when the value is false, 'false' when it is true; anything else is an error."""

    def __init__(self, value: SomeSubstitutionsType) -> None:
        super().__init__()
        self.__value = normalize_to_list_of_substitutions(value)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> NotSubstitution:
        """Build from `$(not value)`."""
        if len(data) != 1:
            raise ValueError("$(not) takes exactly one operand")
        return cls(list(data[0]))

    @property
    def value(self) -> list[Substitution]:
        """Return the operand, as substitutions."""
        return self.__value

    def describe(self) -> str:
        """Return `Not(value)`."""
        return f"Not({describe_substitutions(self.__value)})"

    def perform(self, context: LaunchContext) -> str:
        """Return the negation."""
        return to_text(not to_bool(perform_substitutions(context, self.__value), "$(not)"))
