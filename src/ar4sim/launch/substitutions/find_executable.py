"""`$(find-exec name)`: the full path of an executable on PATH."""

from __future__ import annotations

import os
import shutil
import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution
from ar4sim.launch.utilities.normalize_to_list_of_substitutions import (
    describe_substitutions,
    normalize_to_list_of_substitutions,
)
from ar4sim.launch.utilities.perform_substitutions import perform_substitutions

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


@expose_substitution("find-exec")
class FindExecutable(Substitution):
    """The path of `name` on the launch's PATH, then beside the running Python interpreter.

    The second place matters when ar4sim runs from a virtual environment that is not activated:
    its console scripts (xacro) sit beside its interpreter but not on PATH.
    """

    def __init__(self, *, name: SomeSubstitutionsType) -> None:
        super().__init__()
        self.__name = normalize_to_list_of_substitutions(name)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> FindExecutable:
        """Build from `$(find-exec name)`."""
        if len(data) != 1:
            raise ValueError("$(find-exec) takes exactly one name")
        return cls(name=list(data[0]))

    @property
    def name(self) -> list[Substitution]:
        """Return the executable name, as substitutions."""
        return self.__name

    def describe(self) -> str:
        """Return `FindExec(name)`."""
        return f"FindExec({describe_substitutions(self.__name)})"

    def perform(self, context: LaunchContext) -> str:
        """Return the path; raise SubstitutionFailure naming the folders searched."""
        name = perform_substitutions(context, self.__name)
        path = context.environment.get("PATH", "")
        beside = os.path.dirname(sys.executable)
        found = shutil.which(name, path=path) or shutil.which(name, path=beside)
        if found is None:
            raise SubstitutionFailure(
                f"executable '{name}' not found on PATH ({path}) nor in {beside}"
            )
        return found
