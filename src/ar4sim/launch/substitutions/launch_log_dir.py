"""`$(log_dir)` (or `$(launch_log_dir)`): the folder this launch writes its logs to."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ar4sim.launch.frontend.expose import expose_substitution
from ar4sim.launch.substitution import Substitution

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


# Two spellings, as in ROS 2: each decorator registers one of them
@expose_substitution("launch_log_dir")
@expose_substitution("log_dir")
class LaunchLogDir(Substitution):
    """The absolute path of the launch's log folder."""

    @classmethod
    def parse(cls, data: Sequence[Sequence[Substitution]]) -> LaunchLogDir:
        """Build from `$(log_dir)`."""
        if data:
            raise ValueError("$(log_dir) takes no arguments")
        return cls()

    def describe(self) -> str:
        """Return `LaunchLogDir()`."""
        return "LaunchLogDir()"

    def perform(self, context: LaunchContext) -> str:
        """Return the running launch's folder; outside a run, the one launch logging uses."""
        if context.runtime is not None:
            return str(context.runtime.log_dir)
        # Imported when first needed, so that importing the substitutions does not load logging.
        from ar4sim.launch.logging import launch_config

        return str(launch_config.log_dir)
