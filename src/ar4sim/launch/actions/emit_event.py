"""Emit an event when visited."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class EmitEvent(Action):
    """Queue `event` for the launch's event handlers."""

    def __init__(self, *, event: Event, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__event = event

    @property
    def event(self) -> Event:
        """Return the event."""
        return self.__event

    def describe(self) -> str:
        """Return `EmitEvent(event)`."""
        return f"EmitEvent({self.__event.describe()})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Queue the event."""
        context.emit_event_sync(self.__event)
        return None
