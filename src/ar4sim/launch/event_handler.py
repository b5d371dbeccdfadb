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
        if not callable(matcher):
            raise TypeError(
                f"an event handler's matcher must be a callable taking the event, got {matcher!r}"
            )
        self._matcher = matcher
        self.handle_once = handle_once

    @property
    def handler_description(self) -> str | None:
        """Return what the handler does, in words (subclasses say; None if unknown)."""
        return None

    @property
    def matcher_description(self) -> str | None:
        """Return which events the handler answers, in words (subclasses say; None if unknown)."""
        return None

    def matches(self, event: Event) -> bool:
        """Return whether this handler answers `event`."""
        return bool(self._matcher(event))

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
        elif isinstance(entities, Iterable) and not isinstance(entities, str | bytes):
            self.entities = list(entities)
        else:
            raise TypeError(
                "an EventHandler's entities must be a LaunchDescriptionEntity or an iterable of "
                f"them, got {type(entities).__name__}"
            )

    def describe_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the fixed entities, for introspection."""
        return list(self.entities)

    def handle(self, event: Event, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Return the fixed entities."""
        super().handle(event, context)
        return list(self.entities)
