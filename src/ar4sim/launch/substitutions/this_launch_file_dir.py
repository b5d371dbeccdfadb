"""`$(dirname)`: the folder of the launch file being loaded."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


@expose_substitution("dirname")
class ThisLaunchFileDir(Substitution):
    """The absolute folder of the launch file whose entities are being visited."""

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> ThisLaunchFileDir:
        """Build from `$(dirname)`."""
        if data:
            raise ValueError("$(dirname) takes no arguments")
        return cls()

    def describe(self) -> str:
        """Return `ThisLaunchFileDir()`."""
        return "ThisLaunchFileDir()"

    def perform(self, context: LaunchContext) -> str:
        """Return the folder; raise SubstitutionFailure outside a launch file."""
        try:
            return str(context.locals.current_launch_file_directory)
        except AttributeError:
            raise SubstitutionFailure("ThisLaunchFileDir used outside of a launch file") from None
