"""Load a launch file of any supported kind: Python, XML or YAML.

As in ROS 2, a `.py` file is Python and a file a front-end knows by its extension is markup;
their errors are reported as they are, naming the file and line. A file with any other name is
tried as markup and then as Python, and the error then lists what each said.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from ar4sim.launch.errors import InvalidLaunchFileError, LaunchFileNotFoundError
from ar4sim.launch.launch_description_sources.frontend_launch_file_utilities import (
    get_launch_description_from_frontend_launch_file,
)
from ar4sim.launch.launch_description_sources.python_launch_file_utilities import (
    get_launch_description_from_python_launch_file,
)

if TYPE_CHECKING:
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_description import LaunchDescription


def get_launch_description_from_any_launch_file(
    launch_file_path: str | os.PathLike[str],
    *,
    parser: type[Parser] | None = None,
) -> LaunchDescription:
    """Return the description of the Python, XML or YAML launch file at `launch_file_path`."""
    from ar4sim.launch.frontend.errors import list_errors
    from ar4sim.launch.frontend.parser import Parser

    path = os.fspath(launch_file_path)
    if not os.path.isfile(path):
        raise LaunchFileNotFoundError(f"launch file not found: {path}")
    name = os.path.basename(path)
    if name.endswith(".py"):
        return get_launch_description_from_python_launch_file(path)
    if Parser.is_filename_valid(name):
        return get_launch_description_from_frontend_launch_file(path, parser=parser)
    errors: list[Exception] = []
    for load in (
        lambda: get_launch_description_from_frontend_launch_file(path, parser=parser),
        lambda: get_launch_description_from_python_launch_file(path),
    ):
        try:
            return load()
        except Exception as exc:
            errors.append(exc)
    known = ", ".join(
        sorted({".py", *(f".{e}" for e in Parser.get_file_extensions_from_parsers())})
    )
    raise InvalidLaunchFileError(
        f"{path}: not a launch file of a known kind (known extensions: {known}); "
        f"reading it as markup and as Python said:\n{list_errors(errors)}"
    ) from errors[0]
