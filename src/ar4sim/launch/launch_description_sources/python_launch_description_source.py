"""The description of a Python launch file, loaded when first needed."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.launch_description_sources.launch_description_source import (
    LaunchDescriptionSource,
)

if TYPE_CHECKING:
    from ar4sim.launch.launch_description import LaunchDescription
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class PythonLaunchDescriptionSource(LaunchDescriptionSource):
    """Loads a Python launch file at the evaluated `launch_file_path`."""

    method = "interpreted python launch file"

    def __init__(self, launch_file_path: SomeSubstitutionsType) -> None:
        super().__init__(None, launch_file_path)

    def load(self, path: str) -> LaunchDescription:
        """Load the file at `path`."""
        from ar4sim.launch.launch_description_sources.python_launch_file_utilities import (
            get_launch_description_from_python_launch_file,
        )

        return get_launch_description_from_python_launch_file(path)
