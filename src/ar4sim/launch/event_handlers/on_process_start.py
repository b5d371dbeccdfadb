"""Answer a process (or embedded node) that started with entities or a function."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.event_handlers.on_action_event_base import OnActionEventBase, TargetAction
from ar4sim.launch.event_handlers.responses import Response, describe_response, respond
from ar4sim.launch.events.process_events import ProcessStarted

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class OnProcessStart(OnActionEventBase):
    """On `ProcessStarted` of `target_action` (any if None) visit `on_start`, or call it."""

    def __init__(
        self, *, target_action: TargetAction = None, on_start: Response, handle_once: bool = False
    ) -> None:
        super().__init__(
            event_type=ProcessStarted, target_action=target_action, handle_once=handle_once
        )
        self.on_start = on_start

    def describe(self) -> str:
        """Return `OnProcessStart(target)`."""
        return f"OnProcessStart({self._target_text()})"

    def describe_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the fixed entities of the response, for introspection."""
        return describe_response(self.on_start)

    def handle(self, event: Event, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Return the response's entities for `event`."""
        super().handle(event, context)
        return respond(self.on_start, event, context)
