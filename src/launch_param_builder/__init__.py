"""The `launch_param_builder` API that MoveIt launch files import, over ar4sim's package index.

`ParameterBuilder(package).yaml("config/x.yaml").to_dict()` gathers parameters from files of a
package's share folder into one dict, as the ROS 2 package of this name does.
"""

from launch_param_builder.launch_param_builder import ParameterBuilder
from launch_param_builder.utils import (
    ParameterBuilderFileNotFoundError,
    ParameterValueType,
    get_path,
    load_file,
    load_xacro,
    load_yaml,
)

__all__ = [
    "ParameterBuilder",
    "ParameterBuilderFileNotFoundError",
    "ParameterValueType",
    "get_path",
    "load_file",
    "load_xacro",
    "load_yaml",
]
