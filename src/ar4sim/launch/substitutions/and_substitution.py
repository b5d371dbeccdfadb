"""`$(and a b)`: the boolean and of two boolean words."""

from __future__ import annotations

from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitutions.binary_boolean import BinaryBooleanSubstitution


@expose_substitution("and")
class AndSubstitution(BinaryBooleanSubstitution):
    """'true' or 'false': the and of both operands, each of which must be a boolean word."""

    tag = "and"
    label = "And"

    @staticmethod
    def combine(left: bool, right: bool) -> bool:
        """Return `left and right`."""
        return left and right
