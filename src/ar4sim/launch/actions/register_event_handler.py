"""Register an event handler with the launch when visited."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action

if TYPE_CHECKING:
    from ar4sim.launch.event_handler import BaseEventHandler
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class RegisterEventHandler(Action):
    """Add `event_handler` to the context; from then on it answers matching events."""

    def __init__(self, event_handler: BaseEventHandler, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__handler = event_handler

    @property
    def event_handler(self) -> BaseEventHandler:
        """Return the handler."""
        return self.__handler

    def describe(self) -> str:
        """Return `RegisterEventHandler(handler)`."""
        return f"RegisterEventHandler({self.__handler.describe()})"

    def describe_conditional_sub_entities(
        self,
    ) -> list[tuple[str, Sequence[LaunchDescriptionEntity]]]:
        """Return the entities the handler visits when its event comes."""
        entities: list[LaunchDescriptionEntity] = getattr(
            self.__handler, "describe_entities", lambda: []
        )()
        return [(self.__handler.describe(), entities)] if entities else []

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Register the handler."""
        context.register_event_handler(self.__handler)
        return None
