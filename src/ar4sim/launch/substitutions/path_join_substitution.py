"""Join path segments, each of which may be substitutions, with the OS separator."""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import TYPE_CHECKING

from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class PathJoinSubstitution(Substitution):
    """`os.path.join` of the evaluated segments; `/` appends one more segment."""

    def __init__(self, substitutions: Iterable[SomeSubstitutionsType]) -> None:
        super().__init__()
        self.__segments = [normalize_to_list_of_substitutions(seg) for seg in substitutions]

    @property
    def substitutions(self) -> list[list[Substitution]]:
        """Return the segments."""
        return self.__segments

    def __truediv__(self, other: SomeSubstitutionsType) -> PathJoinSubstitution:
        return PathJoinSubstitution([*self.__segments, other])

    def describe(self) -> str:
        """Return `PathJoin([...])`."""
        inner = ", ".join(describe_substitutions(seg) for seg in self.__segments)
        return f"PathJoin([{inner}])"

    def perform(self, context: LaunchContext) -> str:
        """Return the joined path."""
        # Each part is performed directly, as ROS 2 does, so a path of plain text joins even
        # without a context (`perform(None)`).
        parts = ["".join(sub.perform(context) for sub in seg) for seg in self.__segments]
        return os.path.join(*parts) if parts else ""
