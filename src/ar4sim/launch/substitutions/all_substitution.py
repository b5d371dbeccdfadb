"""`$(all a b …)`: 'true' when every operand is true (and when there are none)."""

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


@expose_substitution("all")
class AllSubstitution(Substitution):
    """'true' or 'false': the and of any number of operands, each a boolean word."""

    def __init__(self, *args: SomeSubstitutionsType) -> None:
        super().__init__()
        self.__args = [normalize_to_list_of_substitutions(arg) for arg in args]

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> AllSubstitution:
        """Build from `$(all a b …)`."""
        return cls(*(list(arg) for arg in data))

    @property
    def args(self) -> list[list[Substitution]]:
        """Return the operands, as substitutions."""
        return self.__args

    def describe(self) -> str:
        """Return `All(a, b, …)`."""
        return f"All({', '.join(describe_substitutions(arg) for arg in self.__args)})"

    def perform(self, context: LaunchContext) -> str:
        """Return whether all operands are true; every operand is read, so each is checked."""
        values = [
            to_bool(perform_substitutions(context, arg), f"$(all) operand {n}")
            for n, arg in enumerate(self.__args, start=1)
        ]
        return to_text(all(values))
