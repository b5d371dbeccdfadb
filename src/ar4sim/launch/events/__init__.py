"""The events of a launch."""

from typing import Any

from ar4sim.launch.events import process
from ar4sim.launch.events.execution_complete import ExecutionComplete
from ar4sim.launch.events.include_launch_description import IncludeLaunchDescription
from ar4sim.launch.events.matchers import matches_action
from ar4sim.launch.events.process_events import (
    ProcessExited,
    ProcessIO,
    ProcessStarted,
    RunningProcessEvent,
)
from ar4sim.launch.events.shutdown import Shutdown

__all__ = [
    "ExecutionComplete",
    "IncludeLaunchDescription",
    "ProcessExited",
    "ProcessIO",
    "ProcessStarted",
    "RunningProcessEvent",
    "Shutdown",
    "TimerEvent",
    "matches_action",
    "process",
]


def __getattr__(name: str) -> Any:
    # TimerEvent lives with TimerAction; importing it here eagerly would be circular.
    if name == "TimerEvent":
        from ar4sim.launch.actions.timer_action import TimerEvent

        return TimerEvent
    raise AttributeError(f"module 'launch.events' has no attribute '{name}'")
