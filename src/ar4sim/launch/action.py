"""The base class of actions: entities that act on the context when visited."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity

if TYPE_CHECKING:
    from ar4sim.launch.condition import Condition
    from ar4sim.launch.frontend.entity import Entity
    from ar4sim.launch.frontend.parser import Parser
    from ar4sim.launch.launch_context import LaunchContext


class Action(LaunchDescriptionEntity):
    """An entity that acts in `execute(context)`, and returns the entities to visit next.

    When the action has a condition, the condition is evaluated first and a false one skips it.
    Once an executed action (and its future, if it has one) completes, an `ExecutionComplete`
    event is emitted, but only when some handler would answer it, so as not to flood the queue.
    """

    def __init__(self, *, condition: Condition | None = None) -> None:
        self.__condition = condition
        self.source_location: str | None = None
        """"file:line" of the markup that declared this action, when a front-end did."""

    @staticmethod
    def parse(entity: Entity, parser: Parser) -> Any:
        """Return `Action` and the keyword arguments every action takes from markup (`if`).

        As in ROS 2, a subclass's `parse` may build on these and return `(cls, kwargs)`; ar4sim's
        own return the built action (the front-end takes either). `Action` itself has no tag.
        """
        condition = parser.parse_condition(entity)
        return Action, ({} if condition is None else {"condition": condition})

    @property
    def condition(self) -> Condition | None:
        """Return the condition that guards this action, or None."""
        return self.__condition

    def describe(self) -> str:
        """Return a one-line description of the action."""
        return f"{type(self).__name__}()"

    def get_sub_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the entities this action yields when executed, for introspection."""
        return []

    def describe_sub_entities(self) -> list[LaunchDescriptionEntity]:
        """Return `get_sub_entities()` when unconditional (a condition makes them conditional)."""
        return self.get_sub_entities() if self.__condition is None else []

    def describe_conditional_sub_entities(
        self,
    ) -> list[tuple[str, Sequence[LaunchDescriptionEntity]]]:
        """Return `get_sub_entities()` under this action's condition, if it has one."""
        if self.__condition is None:
            return []
        return [(f"Conditionally included by {self.describe()}", self.get_sub_entities())]

    def visit(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Evaluate the condition and, if it holds, execute."""
        if self.__condition is not None and not self.__condition.evaluate(context):
            return None
        try:
            return self.execute(context)
        finally:
            self.__announce_completion(context)

    def __announce_completion(self, context: LaunchContext) -> None:
        from ar4sim.launch.events.execution_complete import ExecutionComplete

        event = ExecutionComplete(action=self)
        if not context.would_handle_event(event):
            return
        future = self.get_asyncio_future()
        if future is None:
            context.emit_event_sync(event)
        else:
            future.add_done_callback(lambda _: context.emit_event_sync(event))

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Act on `context`; return the entities to visit next."""
        return None
