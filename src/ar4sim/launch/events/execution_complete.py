"""The event an action emits once its execution (and its future, if any) completed."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.event import Event

if TYPE_CHECKING:
    from ar4sim.launch.action import Action


class ExecutionComplete(Event):
    """`action` finished executing."""

    name = "launch.events.ExecutionComplete"

    def __init__(self, *, action: Action) -> None:
        self.action = action

    def describe(self) -> str:
        """Return `ExecutionComplete(<action>)`."""
        return f"ExecutionComplete({self.action.describe()})"
