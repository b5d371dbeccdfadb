"""`$(not-equals a b)`: 'true' when the sides mean different values, else 'false'."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.substitutions.boolean_text import to_text
from ar4sim.launch.substitutions.equals_substitution import EqualsSubstitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import describe_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


@expose_substitution("not-equals")
class NotEqualsSubstitution(EqualsSubstitution):
    """The negation of EqualsSubstitution, comparing the same way (booleans, numbers, text)."""

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> NotEqualsSubstitution:
        """Build from `$(not-equals a b)`."""
        if len(data) != 2:
            raise ValueError("$(not-equals) takes exactly two operands")
        return cls(list(data[0]), list(data[1]))

    def describe(self) -> str:
        """Return `NotEquals(a, b)`."""
        left, right = describe_substitutions(self.left), describe_substitutions(self.right)
        return f"NotEquals({left}, {right})"

    def perform(self, context: LaunchContext) -> str:
        """Return 'true' or 'false'."""
        return to_text(not self.compare(context))
