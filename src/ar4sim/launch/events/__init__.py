"""The events of a launch."""

from ar4sim.launch.events.process_events import (
    ProcessExited,
    ProcessIO,
    ProcessStarted,
    RunningProcessEvent,
)
from ar4sim.launch.events.shutdown import Shutdown

__all__ = ["ProcessExited", "ProcessIO", "ProcessStarted", "RunningProcessEvent", "Shutdown"]
