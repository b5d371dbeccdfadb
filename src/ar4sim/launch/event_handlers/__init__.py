"""The event handlers of ROS 2 launch, one class per module."""

from ar4sim.launch.event_handlers.event_named import event_named
from ar4sim.launch.event_handlers.on_execution_complete import OnExecutionComplete
from ar4sim.launch.event_handlers.on_include_launch_description import (
    OnIncludeLaunchDescription,
)
from ar4sim.launch.event_handlers.on_process_exit import OnProcessExit
from ar4sim.launch.event_handlers.on_process_io import OnProcessIO
from ar4sim.launch.event_handlers.on_process_start import OnProcessStart
from ar4sim.launch.event_handlers.on_shutdown import OnShutdown

__all__ = [
    "OnExecutionComplete",
    "OnIncludeLaunchDescription",
    "OnProcessExit",
    "OnProcessIO",
    "OnProcessStart",
    "OnShutdown",
    "event_named",
]
