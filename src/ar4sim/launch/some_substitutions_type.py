"""The types a launch API accepts where it wants text that may need substituting."""

from __future__ import annotations

from collections.abc import Iterable

from ar4sim.launch.substitution import Substitution

SomeSubstitutionsType = str | Substitution | Iterable[str | Substitution]
"""Text, one substitution, or a sequence of both (joined when evaluated)."""

SomeSubstitutionsType_types_tuple = (str, Substitution, Iterable)
