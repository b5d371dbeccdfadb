"""The event handlers of ROS 2 launch, one class per module."""

from ar4sim.launch.event_handlers.on_process_exit import OnProcessExit
from ar4sim.launch.event_handlers.on_process_io import OnProcessIO
from ar4sim.launch.event_handlers.on_process_start import OnProcessStart
from ar4sim.launch.event_handlers.on_shutdown import OnShutdown

__all__ = ["OnProcessExit", "OnProcessIO", "OnProcessStart", "OnShutdown"]
