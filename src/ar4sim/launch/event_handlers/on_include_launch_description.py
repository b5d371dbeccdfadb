"""Answer an `IncludeLaunchDescription` event by visiting the description it carries."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.event_handler import EventHandler
from ar4sim.launch.events.include_launch_description import IncludeLaunchDescription

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.launch_context import LaunchContext


class OnIncludeLaunchDescription(EventHandler):
    """Visits `event.launch_description` for every IncludeLaunchDescription event."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(
            matcher=lambda event: isinstance(event, IncludeLaunchDescription), **kwargs
        )

    @property
    def handler_description(self) -> str:
        """Return what is visited."""
        return "launch_description"

    @property
    def matcher_description(self) -> str:
        """Return which events match."""
        return "event issubclass of launch.events.IncludeLaunchDescription"

    def handle(self, event: Event, context: LaunchContext) -> Any:
        """Return the event's launch description, to be visited."""
        super().handle(event, context)
        assert isinstance(event, IncludeLaunchDescription)
        return [event.launch_description]
