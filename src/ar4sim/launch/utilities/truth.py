"""The words launch accepts as booleans, shared by conditions and typed values."""

from __future__ import annotations

TRUE_WORDS = ("true", "1")
FALSE_WORDS = ("false", "0")


def parse_truth(text: str, what: str) -> bool:
    """Return the boolean `text` spells (case-insensitive); raise ValueError naming `what`."""
    word = text.strip().lower()
    if word in TRUE_WORDS:
        return True
    if word in FALSE_WORDS:
        return False
    raise ValueError(
        f"{what}: '{text}' is not a boolean; valid values are "
        f"{', '.join(TRUE_WORDS + FALSE_WORDS)} (any case)"
    )
