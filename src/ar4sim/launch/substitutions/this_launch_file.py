"""`$(filename)`: the path of the launch file being loaded."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.errors import SubstitutionFailure
from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


@expose_substitution("filename")
class ThisLaunchFile(Substitution):
    """The absolute path of the launch file whose entities are being visited."""

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> ThisLaunchFile:
        """Build from `$(filename)`."""
        if data:
            raise ValueError("$(filename) takes no arguments")
        return cls()

    def describe(self) -> str:
        """Return `ThisLaunchFile()`."""
        return "ThisLaunchFile()"

    def perform(self, context: LaunchContext) -> str:
        """Return the path; raise SubstitutionFailure outside a launch file."""
        try:
            return str(context.locals.current_launch_file_path)
        except AttributeError:
            raise SubstitutionFailure("ThisLaunchFile used outside of a launch file") from None
