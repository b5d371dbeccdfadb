"""How the boolean substitutions read their operands and write their result."""

from __future__ import annotations

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.utilities.truth import parse_truth


def to_bool(text: str, what: str) -> bool:
    """Return the boolean `text` spells; raise SubstitutionFailure naming `what`."""
    try:
        return parse_truth(text, what)
    except ValueError as exc:
        raise SubstitutionFailure(str(exc)) from exc


def to_text(value: bool) -> str:
    """Return 'true' or 'false'."""
    return "true" if value else "false"
