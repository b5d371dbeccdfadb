"""The base class of actions: entities that act on the context when visited."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity

if TYPE_CHECKING:
    from ar4sim.launch.condition import Condition
    from ar4sim.launch.launch_context import LaunchContext


class Action(LaunchDescriptionEntity):
    """An entity that acts in `execute(context)`, and returns the entities to visit next.

    When the action has a condition, the condition is evaluated first and a false one skips it.
    """

    def __init__(self, *, condition: Condition | None = None) -> None:
        self.__condition = condition
        self.source_location: str | None = None
        """"file:line" of the markup that declared this action, when a front-end did."""

    @property
    def condition(self) -> Condition | None:
        """Return the condition that guards this action, or None."""
        return self.__condition

    def describe(self) -> str:
        """Return a one-line description of the action."""
        return f"{type(self).__name__}()"

    def visit(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Evaluate the condition and, if it holds, execute."""
        if self.__condition is not None and not self.__condition.evaluate(context):
            return None
        return self.execute(context)

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Act on `context`; return the entities to visit next."""
        return None
