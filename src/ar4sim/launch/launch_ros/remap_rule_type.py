"""Types of remap rules: as given (text or substitutions) and normalized (substitutions)."""

from collections.abc import Iterable

from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType
from ar4sim.launch.substitution import Substitution

SomeRemapRule = tuple[SomeSubstitutionsType, SomeSubstitutionsType]
SomeRemapRules = Iterable[SomeRemapRule]
RemapRule = tuple[tuple[Substitution, ...], tuple[Substitution, ...]]
RemapRules = Iterable[RemapRule]
