"""`$(or a b)`: the boolean or of two boolean words."""

from __future__ import annotations

from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitutions.binary_boolean import BinaryBooleanSubstitution


@expose_substitution("or")
class OrSubstitution(BinaryBooleanSubstitution):
    """'true' or 'false': the or of both operands, each of which must be a boolean word."""

    tag = "or"
    label = "Or"

    @staticmethod
    def combine(left: bool, right: bool) -> bool:
        """Return `left or right`."""
        return left or right
