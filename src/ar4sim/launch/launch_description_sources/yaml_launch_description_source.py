"""The description of a YAML launch file (`launch_yaml`'s source), loaded when first needed."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.launch_description_sources.frontend_launch_description_source import (
    FrontendLaunchDescriptionSource,
)

if TYPE_CHECKING:
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class YAMLLaunchDescriptionSource(FrontendLaunchDescriptionSource):
    """Loads a YAML launch file at the evaluated `launch_file_path`."""

    def __init__(self, launch_file_path: SomeSubstitutionsType) -> None:
        from ar4sim.launch.frontend.yaml_loader import YamlParser

        super().__init__(launch_file_path, method="interpreted YAML launch file", parser=YamlParser)
