"""Load an XML or YAML launch file through the front-end parser."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from ar4sim.launch.errors import InvalidFrontendLaunchFileError

if TYPE_CHECKING:
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_description import LaunchDescription

__all__ = [
    "InvalidFrontendLaunchFileError",
    "get_launch_description_from_frontend_launch_file",
    "parse_frontend_text",
]


def parse_frontend_text(text: str, kind: str, source: str) -> LaunchDescription:
    """Return the description in `text` (`kind` 'xml' or 'yaml'); `source` names it in errors."""
    from ar4sim.launch.frontend.xml_loader import XmlParser, load_xml
    from ar4sim.launch.frontend.yaml_loader import YamlParser, load_yaml

    if kind == "xml":
        return XmlParser().parse_description(load_xml(text, source))
    if kind == "yaml":
        return YamlParser().parse_description(load_yaml(text, source))
    raise InvalidFrontendLaunchFileError(f"unknown front-end '{kind}'; valid: xml, yaml")


def get_launch_description_from_frontend_launch_file(
    frontend_launch_file_path: str | os.PathLike[str],
    *,
    parser: type[Parser] | None = None,
) -> LaunchDescription:
    """Return the description of a markup launch file; `parser` picks a front-end (default any).

    The front-end is chosen by the file's extension, falling back to trying each (see
    `Parser.load`); errors name the file by its absolute path, and the line.
    """
    from ar4sim.launch.frontend.parser import Parser

    path = os.path.abspath(os.fspath(frontend_launch_file_path))
    root, parser_instance = (parser or Parser).load(path)
    return parser_instance.parse_description(root)
