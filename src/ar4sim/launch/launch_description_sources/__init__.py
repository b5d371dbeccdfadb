"""Where launch descriptions come from: objects, Python files, XML and YAML files."""

from ar4sim.launch.errors import InvalidFrontendLaunchFileError, InvalidLaunchFileError
from ar4sim.launch.launch_description_sources.any_launch_description_source import (
    AnyLaunchDescriptionSource,
)
from ar4sim.launch.launch_description_sources.any_launch_file_utilities import (
    get_launch_description_from_any_launch_file,
)
from ar4sim.launch.launch_description_sources.frontend_launch_description_source import (
    FrontendLaunchDescriptionSource,
)
from ar4sim.launch.launch_description_sources.frontend_launch_file_utilities import (
    get_launch_description_from_frontend_launch_file,
)
from ar4sim.launch.launch_description_sources.launch_description_source import (
    LaunchDescriptionSource,
)
from ar4sim.launch.launch_description_sources.python_launch_description_source import (
    PythonLaunchDescriptionSource,
)
from ar4sim.launch.launch_description_sources.python_launch_file_utilities import (
    InvalidPythonLaunchFileError,
    get_launch_description_from_python_launch_file,
    load_python_launch_file_as_module,
)
from ar4sim.launch.launch_description_sources.xml_launch_description_source import (
    XMLLaunchDescriptionSource,
)
from ar4sim.launch.launch_description_sources.yaml_launch_description_source import (
    YAMLLaunchDescriptionSource,
)

__all__ = [
    "AnyLaunchDescriptionSource",
    "FrontendLaunchDescriptionSource",
    "InvalidFrontendLaunchFileError",
    "InvalidLaunchFileError",
    "InvalidPythonLaunchFileError",
    "LaunchDescriptionSource",
    "PythonLaunchDescriptionSource",
    "XMLLaunchDescriptionSource",
    "YAMLLaunchDescriptionSource",
    "get_launch_description_from_any_launch_file",
    "get_launch_description_from_frontend_launch_file",
    "get_launch_description_from_python_launch_file",
    "load_python_launch_file_as_module",
]
