"""The description of a YAML launch file (`launch_yaml`'s source), loaded when first needed."""

from __future__ import annotations

from ar4sim.launch.launch_description_sources.frontend_launch_description_source import (
    FrontendLaunchDescriptionSource,
)


class YAMLLaunchDescriptionSource(FrontendLaunchDescriptionSource):
    """Loads a YAML launch file at the evaluated `launch_file_path`."""

    method = "interpreted YAML launch file"
