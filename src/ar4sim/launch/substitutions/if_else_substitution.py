"""`$(if cond a [b])`: one of two values, chosen by a boolean condition when the launch runs."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.substitutions.boolean_text import to_bool
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_substitution("if")
class IfElseSubstitution(Substitution):
    """`if_value` when `condition` is true, else `else_value`; either may be left out ('')."""

    def __init__(
        self,
        condition: SomeSubstitutionsType,
        if_value: SomeSubstitutionsType = "",
        else_value: SomeSubstitutionsType = "",
    ) -> None:
        super().__init__()
        # Both empty would give '' whatever the condition says: surely a mistake (as in ROS 2)
        if if_value == "" and else_value == "":
            raise RuntimeError(
                "IfElseSubstitution needs an if_value or an else_value; both are empty"
            )
        self._condition = normalize_to_list_of_substitutions(condition)
        self._if_value = normalize_to_list_of_substitutions(if_value)
        self._else_value = normalize_to_list_of_substitutions(else_value)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> IfElseSubstitution:
        """Build from `$(if condition if_value [else_value])`."""
        if len(data) not in (2, 3):
            raise ValueError("$(if) takes a condition, an if value and an optional else value")
        else_value = list(data[2]) if len(data) == 3 else ""
        return cls(list(data[0]), list(data[1]), else_value)

    @property
    def condition(self) -> list[Substitution]:
        """Return the condition, as substitutions."""
        return self._condition

    @property
    def if_value(self) -> list[Substitution]:
        """Return the value given when the condition is true."""
        return self._if_value

    @property
    def else_value(self) -> list[Substitution]:
        """Return the value given when the condition is false."""
        return self._else_value

    def describe(self) -> str:
        """Return `IfElse(condition, if_value, else_value)`."""
        parts = (self._condition, self._if_value, self._else_value)
        return f"IfElse({', '.join(describe_substitutions(part) for part in parts)})"

    def perform(self, context: LaunchContext) -> str:
        """Evaluate the condition, then only the value it picks."""
        text = perform_substitutions(context, self._condition)
        chosen = self._if_value if to_bool(text, "$(if) condition") else self._else_value
        return perform_substitutions(context, chosen)
