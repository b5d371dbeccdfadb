"""What `$(and a b)` and `$(or a b)` share: two boolean words in, one boolean word out."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.substitutions.boolean_text import to_bool, to_text
from ar4sim.launch.substitutions.two_operands import TwoOperandSubstitution
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


class BinaryBooleanSubstitution(TwoOperandSubstitution):
    """'true' or 'false' from two operands, each of which must be a boolean word.

    A subclass names its tag (`tag`, as in `$(and)`), its `describe()` name (`label`) and how
    the two truths combine (`combine`).
    """

    @staticmethod
    def combine(left: bool, right: bool) -> bool:
        """Return the result of the two operands' truths."""
        raise NotImplementedError

    def perform(self, context: LaunchContext) -> str:
        """Return the combination of both operands' truths."""
        left = to_bool(perform_substitutions(context, self.left), f"$({self.tag}) left operand")
        right = to_bool(perform_substitutions(context, self.right),
                        f"$({self.tag}) right operand")
        return to_text(self.combine(left, right))
