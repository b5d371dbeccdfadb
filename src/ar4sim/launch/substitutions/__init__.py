"""The substitutions of ROS 2 launch, one class per module."""

from ar4sim.launch.substitutions.all_substitution import AllSubstitution
from ar4sim.launch.substitutions.and_substitution import AndSubstitution
from ar4sim.launch.substitutions.anon_name import AnonName
from ar4sim.launch.substitutions.any_substitution import AnySubstitution
from ar4sim.launch.substitutions.command import Command
from ar4sim.launch.substitutions.environment_variable import EnvironmentVariable
from ar4sim.launch.substitutions.equals_substitution import EqualsSubstitution
from ar4sim.launch.substitutions.file_content import FileContent
from ar4sim.launch.substitutions.find_executable import FindExecutable
from ar4sim.launch.substitutions.if_else_substitution import IfElseSubstitution
from ar4sim.launch.substitutions.launch_configuration import LaunchConfiguration
from ar4sim.launch.substitutions.launch_log_dir import LaunchLogDir
from ar4sim.launch.substitutions.local_substitution import LocalSubstitution
from ar4sim.launch.substitutions.not_equals_substitution import NotEqualsSubstitution
from ar4sim.launch.substitutions.not_substitution import NotSubstitution
from ar4sim.launch.substitutions.or_substitution import OrSubstitution
from ar4sim.launch.substitutions.path_join_substitution import PathJoinSubstitution
from ar4sim.launch.substitutions.python_expression import PythonExpression
from ar4sim.launch.substitutions.substitution_failure import SubstitutionFailure
from ar4sim.launch.substitutions.text_substitution import TextSubstitution
from ar4sim.launch.substitutions.this_launch_file import ThisLaunchFile
from ar4sim.launch.substitutions.this_launch_file_dir import ThisLaunchFileDir

__all__ = [
    "AllSubstitution",
    "AndSubstitution",
    "AnonName",
    "AnySubstitution",
    "Command",
    "EnvironmentVariable",
    "EqualsSubstitution",
    "FileContent",
    "FindExecutable",
    "IfElseSubstitution",
    "LaunchConfiguration",
    "LaunchLogDir",
    "LocalSubstitution",
    "NotEqualsSubstitution",
    "NotSubstitution",
    "OrSubstitution",
    "PathJoinSubstitution",
    "PythonExpression",
    "SubstitutionFailure",
    "TextSubstitution",
    "ThisLaunchFile",
    "ThisLaunchFileDir",
]
