"""What `$(and a b)` and `$(or a b)` share: two boolean words in, one boolean word out."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, ClassVar, Self

from ar4sim.launch.substitution import Substitution
from ar4sim.launch.substitutions.boolean_text import to_bool, to_text
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class BinaryBooleanSubstitution(Substitution):
    """'true' or 'false' from two operands, each of which must be a boolean word.

    A subclass names its tag (`tag`, as in `$(and)`), its `describe()` name (`label`) and how
    the two truths combine (`combine`).
    """

    tag: ClassVar[str]
    label: ClassVar[str]

    def __init__(self, left: SomeSubstitutionsType, right: SomeSubstitutionsType) -> None:
        super().__init__()
        self.__left = normalize_to_list_of_substitutions(left)
        self.__right = normalize_to_list_of_substitutions(right)

    @staticmethod
    def combine(left: bool, right: bool) -> bool:
        """Return the result of the two operands' truths."""
        raise NotImplementedError

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> Self:
        """Build from `$(tag a b)`."""
        if len(data) != 2:
            raise ValueError(f"$({cls.tag}) takes exactly two operands")
        return cls(list(data[0]), list(data[1]))

    @property
    def left(self) -> list[Substitution]:
        """Return the left operand, as substitutions."""
        return self.__left

    @property
    def right(self) -> list[Substitution]:
        """Return the right operand, as substitutions."""
        return self.__right

    def describe(self) -> str:
        """Return `Label(a, b)`."""
        left, right = describe_substitutions(self.__left), describe_substitutions(self.__right)
        return f"{self.label}({left}, {right})"

    def perform(self, context: LaunchContext) -> str:
        """Return the combination of both operands' truths."""
        left = to_bool(perform_substitutions(context, self.__left), f"$({self.tag}) left operand")
        right = to_bool(perform_substitutions(context, self.__right),
                        f"$({self.tag}) right operand")
        return to_text(self.combine(left, right))
