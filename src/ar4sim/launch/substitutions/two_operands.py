"""What every `$(tag a b)` substitution shares: two operands, their parsing and description.

`$(equals)`, `$(not-equals)`, `$(and)` and `$(or)` differ only in what they make of the two
evaluated operands; the operands themselves are held, parsed and described here.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, ClassVar, Self

from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)

if TYPE_CHECKING:
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class TwoOperandSubstitution(Substitution):
    """A substitution of two operands; a subclass names its `tag` and `describe()` `label`."""

    tag: ClassVar[str]
    label: ClassVar[str]

    def __init__(self, left: Any, right: Any) -> None:
        super().__init__()
        self._left = self.operand(left)
        self._right = self.operand(right)

    @staticmethod
    def operand(value: SomeSubstitutionsType) -> list[Substitution]:
        """Return one operand as substitutions (a subclass may accept more kinds of value)."""
        return normalize_to_list_of_substitutions(value)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> Self:
        """Build from `$(tag a b)`."""
        if len(data) != 2:
            raise ValueError(f"$({cls.tag}) takes exactly two operands")
        return cls(list(data[0]), list(data[1]))

    @property
    def left(self) -> list[Substitution]:
        """Return the left operand, as substitutions."""
        return self._left

    @property
    def right(self) -> list[Substitution]:
        """Return the right operand, as substitutions."""
        return self._right

    def describe(self) -> str:
        """Return `Label(a, b)`."""
        left, right = describe_substitutions(self._left), describe_substitutions(self._right)
        return f"{self.label}({left}, {right})"
