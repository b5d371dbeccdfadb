"""The description of an XML launch file (`launch_xml`'s source), loaded when first needed."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.launch_description_sources.frontend_launch_description_source import (
    FrontendLaunchDescriptionSource,
)

if TYPE_CHECKING:
    from ar4sim.launch.some_substitutions_type import SomeSubstitutionsType


class XMLLaunchDescriptionSource(FrontendLaunchDescriptionSource):
    """Loads an XML launch file at the evaluated `launch_file_path`."""

    def __init__(self, launch_file_path: SomeSubstitutionsType) -> None:
        from ar4sim.launch.frontend.xml_loader import XmlParser

        super().__init__(launch_file_path, method="interpreted XML launch file", parser=XmlParser)
