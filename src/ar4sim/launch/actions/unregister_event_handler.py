"""Remove an event handler from the launch when visited."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action

if TYPE_CHECKING:
    from ar4sim.launch.event_handler import BaseEventHandler
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class UnregisterEventHandler(Action):
    """Remove `event_handler` from the context: it answers no event from then on."""

    def __init__(self, event_handler: BaseEventHandler, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.__handler = event_handler

    @property
    def event_handler(self) -> BaseEventHandler:
        """Return the handler."""
        return self.__handler

    def describe(self) -> str:
        """Return `UnregisterEventHandler(handler)`."""
        return f"UnregisterEventHandler({self.__handler.describe()})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Unregister the handler; raise ValueError if it is not registered."""
        context.unregister_event_handler(self.__handler)
        return None
