"""Load an XML or YAML launch file through the front-end parser."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from ar4sim.launch.errors import InvalidLaunchFileError

if TYPE_CHECKING:
    from ar4sim.launch.launch_description import LaunchDescription

FRONTEND_EXTENSIONS = {".xml": "xml", ".yaml": "yaml", ".yml": "yaml"}


def parse_frontend_text(text: str, kind: str, source: str) -> LaunchDescription:
    """Return the description in `text` (`kind` 'xml' or 'yaml'); `source` names it in errors."""
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.frontend.xml_loader import load_xml
    from ar4sim.launch.frontend.yaml_loader import load_yaml

    loaders = {"xml": load_xml, "yaml": load_yaml}
    if kind not in loaders:
        raise InvalidLaunchFileError(f"unknown front-end '{kind}'; valid: {', '.join(loaders)}")
    return Parser().parse_description(loaders[kind](text, source))


def get_launch_description_from_frontend_launch_file(path: str) -> LaunchDescription:
    """Return the description of an XML or YAML launch file, chosen by its extension."""
    ext = os.path.splitext(path)[1].lower()
    if ext not in FRONTEND_EXTENSIONS:
        raise InvalidLaunchFileError(
            f"{path}: not a front-end launch file; valid extensions: "
            f"{', '.join(FRONTEND_EXTENSIONS)}"
        )
    if not os.path.isfile(path):
        raise InvalidLaunchFileError(f"launch file not found: {path}")
    with open(path, encoding="utf-8") as handle:
        text = handle.read()
    return parse_frontend_text(text, FRONTEND_EXTENSIONS[ext], os.path.abspath(path))
