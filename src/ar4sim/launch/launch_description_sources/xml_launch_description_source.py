"""The description of an XML launch file (`launch_xml`'s source), loaded when first needed."""

from __future__ import annotations

from ar4sim.launch.launch_description_sources.frontend_launch_description_source import (
    FrontendLaunchDescriptionSource,
)


class XMLLaunchDescriptionSource(FrontendLaunchDescriptionSource):
    """Loads an XML launch file at the evaluated `launch_file_path`."""

    method = "interpreted XML launch file"
