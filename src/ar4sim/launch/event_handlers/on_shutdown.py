"""Answer the launch's shutdown with entities or a function."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.event_handler import BaseEventHandler
from ar4sim.launch.event_handlers.responses import describe_response
from ar4sim.launch.events.shutdown import Shutdown

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class OnShutdown(BaseEventHandler):
    """On the `Shutdown` event visit `on_shutdown` (or call it with the event and context).

    Fixed entities come back as given (one action stays one action), as in ROS 2.
    """

    def __init__(self, *, on_shutdown: Any, **kwargs: Any) -> None:
        super().__init__(matcher=lambda event: isinstance(event, Shutdown), **kwargs)
        self.on_shutdown = on_shutdown

    def describe(self) -> str:
        """Return `OnShutdown()`."""
        return "OnShutdown()"

    @property
    def handler_description(self) -> str:
        """Return the response's repr."""
        return repr(self.on_shutdown)

    @property
    def matcher_description(self) -> str:
        """Return which events match."""
        return "event issubclass of launch.events.Shutdown"

    def describe_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the fixed entities of the response, for introspection."""
        return describe_response(self.on_shutdown)

    def handle(self, event: Event, context: LaunchContext) -> Any:
        """Return the response's entities (a function's result, or the fixed entities)."""
        super().handle(event, context)
        if callable(self.on_shutdown):
            return self.on_shutdown(event, context)
        return self.on_shutdown
