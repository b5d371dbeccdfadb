"""`$(not-equals a b)`: 'true' when the sides mean different values, else 'false'."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitutions.boolean_text import to_text
from ar4sim.launch.substitutions.equals_substitution import EqualsSubstitution

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


@expose_substitution("not-equals")
class NotEqualsSubstitution(EqualsSubstitution):
    """The negation of EqualsSubstitution, comparing the same way (booleans, numbers, text)."""

    tag = "not-equals"
    label = "NotEquals"

    def perform(self, context: LaunchContext) -> str:
        """Return 'true' or 'false'."""
        return to_text(not self.compare(context))
