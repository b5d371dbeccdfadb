"""The actions of ROS 2 launch, one class per module."""

from ar4sim.launch.actions.append_environment_variable import AppendEnvironmentVariable
from ar4sim.launch.actions.declare_launch_argument import DeclareLaunchArgument
from ar4sim.launch.actions.emit_event import EmitEvent
from ar4sim.launch.actions.execute_local import ExecuteLocal
from ar4sim.launch.actions.execute_process import ExecuteProcess
from ar4sim.launch.actions.group_action import GroupAction
from ar4sim.launch.actions.include_launch_description import IncludeLaunchDescription
from ar4sim.launch.actions.log_info import LogInfo
from ar4sim.launch.actions.opaque_coroutine import OpaqueCoroutine
from ar4sim.launch.actions.opaque_function import OpaqueFunction
from ar4sim.launch.actions.pop_environment import PopEnvironment
from ar4sim.launch.actions.pop_launch_configurations import PopLaunchConfigurations
from ar4sim.launch.actions.push_environment import PushEnvironment
from ar4sim.launch.actions.push_launch_configurations import PushLaunchConfigurations
from ar4sim.launch.actions.register_event_handler import RegisterEventHandler
from ar4sim.launch.actions.reset_environment import ResetEnvironment
from ar4sim.launch.actions.reset_launch_configurations import ResetLaunchConfigurations
from ar4sim.launch.actions.set_environment_variable import SetEnvironmentVariable
from ar4sim.launch.actions.set_launch_configuration import SetLaunchConfiguration
from ar4sim.launch.actions.shutdown_action import Shutdown
from ar4sim.launch.actions.timer_action import TimerAction
from ar4sim.launch.actions.unregister_event_handler import UnregisterEventHandler
from ar4sim.launch.actions.unset_environment_variable import UnsetEnvironmentVariable
from ar4sim.launch.actions.unset_launch_configuration import UnsetLaunchConfiguration

__all__ = [
    "AppendEnvironmentVariable",
    "DeclareLaunchArgument",
    "EmitEvent",
    "ExecuteLocal",
    "ExecuteProcess",
    "GroupAction",
    "IncludeLaunchDescription",
    "LogInfo",
    "OpaqueCoroutine",
    "OpaqueFunction",
    "PopEnvironment",
    "PopLaunchConfigurations",
    "PushEnvironment",
    "PushLaunchConfigurations",
    "RegisterEventHandler",
    "ResetEnvironment",
    "ResetLaunchConfigurations",
    "SetEnvironmentVariable",
    "SetLaunchConfiguration",
    "Shutdown",
    "TimerAction",
    "UnregisterEventHandler",
    "UnsetEnvironmentVariable",
    "UnsetLaunchConfiguration",
]
