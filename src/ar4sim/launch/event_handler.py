"""The base classes of event handlers: a matcher and the entities to visit when it matches."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.launch.event import Event
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class BaseEventHandler:
    """Answers the events `matcher` accepts; `handle` returns what to visit in response."""

    def __init__(self, *, matcher: Callable[[Event], bool], handle_once: bool = False) -> None:
        self._matcher = matcher
        self.handle_once = handle_once

    def matches(self, event: Event) -> bool:
        """Return whether this handler answers `event`."""
        return self._matcher(event)

    def describe(self) -> str:
        """Return a readable form of the handler."""
        return f"{type(self).__name__}()"

    def handle(self, event: Event, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Answer `event`: expose it as `context.locals.event`; return entities to visit."""
        context.extend_locals({"event": event})
        if self.handle_once:
            context.unregister_event_handler(self)
        return None


class EventHandler(BaseEventHandler):
    """A handler whose response is a fixed list of entities."""

    def __init__(
        self,
        *,
        matcher: Callable[[Event], bool],
        entities: Iterable[LaunchDescriptionEntity] | LaunchDescriptionEntity | None = None,
        handle_once: bool = False,
    ) -> None:
        super().__init__(matcher=matcher, handle_once=handle_once)
        from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity

        if entities is None:
            self.entities: list[LaunchDescriptionEntity] = []
        elif isinstance(entities, LaunchDescriptionEntity):
            self.entities = [entities]
        else:
            self.entities = list(entities)

    def handle(self, event: Event, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Return the fixed entities."""
        super().handle(event, context)
        return list(self.entities)
