"""Load a launch file of any supported kind, chosen by its extension."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from ar4sim.launch.errors import InvalidLaunchFileError
from ar4sim.launch.launch_description_sources.frontend_launch_file_utilities import (
    FRONTEND_EXTENSIONS,
    get_launch_description_from_frontend_launch_file,
)
from ar4sim.launch.launch_description_sources.python_launch_file_utilities import (
    get_launch_description_from_python_launch_file,
)

if TYPE_CHECKING:
    from ar4sim.launch.launch_description import LaunchDescription

VALID_EXTENSIONS = (".py", *FRONTEND_EXTENSIONS)


def get_launch_description_from_any_launch_file(path: str) -> LaunchDescription:
    """Return the description of the Python, XML or YAML launch file at `path`."""
    if not os.path.isfile(path):
        raise InvalidLaunchFileError(f"launch file not found: {path}")
    ext = os.path.splitext(path)[1].lower()
    if ext == ".py":
        return get_launch_description_from_python_launch_file(path)
    if ext in FRONTEND_EXTENSIONS:
        return get_launch_description_from_frontend_launch_file(path)
    raise InvalidLaunchFileError(
        f"{path}: unknown launch file kind '{ext}'; valid extensions: {', '.join(VALID_EXTENSIONS)}"
    )
