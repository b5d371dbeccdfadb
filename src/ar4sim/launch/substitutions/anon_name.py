"""`$(anon name)`: a name made unique for this launch, the same each time it is asked."""

from __future__ import annotations

import os
import random
import socket
from collections.abc import Sequence
from typing import TYPE_CHECKING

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


@expose_substitution("anon")
class AnonName(Substitution):
    """`name` with host, pid and a random number appended, cached in the launch configurations."""

    def __init__(self, name: SomeSubstitutionsType) -> None:
        super().__init__()
        self.__name = normalize_to_list_of_substitutions(name)

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> AnonName:
        """Build from `$(anon name)`."""
        if len(data) != 1:
            raise ValueError("$(anon) takes exactly one name")
        return cls(list(data[0]))

    @property
    def name(self) -> list[Substitution]:
        """Return the base name, as substitutions."""
        return self.__name

    def describe(self) -> str:
        """Return `AnonName(name)`."""
        return f"AnonName({describe_substitutions(self.__name)})"

    def perform(self, context: LaunchContext) -> str:
        """Return the unique name, computing it on first use."""
        name = perform_substitutions(context, self.__name)
        key = "anon" + name
        if key not in context.launch_configurations:
            host = socket.gethostname().replace("-", "_").replace(".", "_")
            context.launch_configurations[key] = (
                f"{name}_{host}_{os.getpid()}_{random.randint(0, 2**63)}"
            )
        return context.launch_configurations[key]
