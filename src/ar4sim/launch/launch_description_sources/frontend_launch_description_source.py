"""The description of an XML or YAML launch file, loaded when first needed."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.launch_description_sources.launch_description_source import (
    LaunchDescriptionSource,
)

if TYPE_CHECKING:
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_description import LaunchDescription
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class FrontendLaunchDescriptionSource(LaunchDescriptionSource):
    """Loads a markup launch file at the evaluated `launch_file_path`, with `parser`."""

    method = "interpreted frontend launch file"

    def __init__(
        self,
        launch_file_path: SomeSubstitutionsType,
        *,
        method: str | None = None,
        parser: type[Parser] | None = None,
    ) -> None:
        super().__init__(None, launch_file_path, method)
        self._parser = parser

    def load(self, path: str) -> LaunchDescription:
        """Load the file at `path` with this source's front-end (by default, any that fits)."""
        from ar4sim.launch.launch_description_sources.frontend_launch_file_utilities import (
            get_launch_description_from_frontend_launch_file,
        )

        return get_launch_description_from_frontend_launch_file(path, parser=self._parser)
