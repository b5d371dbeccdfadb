"""Answer the launch's shutdown with entities or a function."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.event_handler import BaseEventHandler
from ar4sim.launch.event_handlers.responses import Response, describe_response, respond
from ar4sim.launch.events.shutdown import Shutdown

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class OnShutdown(BaseEventHandler):
    """On the `Shutdown` event visit `on_shutdown` (or call it with the event and context)."""

    def __init__(self, *, on_shutdown: Response, handle_once: bool = False) -> None:
        super().__init__(matcher=lambda event: isinstance(event, Shutdown), handle_once=handle_once)
        self.on_shutdown = on_shutdown

    def describe(self) -> str:
        """Return `OnShutdown()`."""
        return "OnShutdown()"

    def describe_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the fixed entities of the response, for introspection."""
        return describe_response(self.on_shutdown)

    def handle(self, event: Event, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Return the response's entities."""
        super().handle(event, context)
        return respond(self.on_shutdown, event, context)
