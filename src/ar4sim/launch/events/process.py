"""`launch.events.process`: the process events, under the module name ROS 2 uses."""

from ar4sim.launch.events.process_events import (
    ProcessExited,
    ProcessIO,
    ProcessStarted,
    RunningProcessEvent,
)

__all__ = ["ProcessExited", "ProcessIO", "ProcessStarted", "RunningProcessEvent"]
