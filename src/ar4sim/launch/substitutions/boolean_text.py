"""How the boolean substitutions read their operands and write their result."""

from __future__ import annotations

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.utilities.type_utils import coerce_to_type

BOOLEAN_WORDS = "true/false, yes/no, on/off (any of YAML's spellings) or 1/0"
"""What an operand of $(not), $(and), $(if) … may say: ROS 2 reads them as YAML booleans."""


def to_bool(text: str, what: str) -> bool:
    """Return the boolean `text` spells; raise SubstitutionFailure naming `what`."""
    try:
        value = coerce_to_type(text, bool)
    except ValueError:
        raise SubstitutionFailure(
            f"{what}: '{text}' is not a boolean; valid values are {BOOLEAN_WORDS}"
        ) from None
    return bool(value)


def to_text(value: bool) -> str:
    """Return 'true' or 'false'."""
    return "true" if value else "false"
