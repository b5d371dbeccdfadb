"""The base of everything a launch description holds: actions and descriptions themselves."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import asyncio

    from ar4sim.launch.launch_context import LaunchContext


class LaunchDescriptionEntity:
    """Something the launch service visits; visiting may return more entities to visit."""

    def describe(self) -> str:
        """Return a one-line description of the entity, evaluating nothing.

        Every kind of entity says what it is: the base raises NotImplementedError, as in ROS 2.
        """
        raise NotImplementedError(f"{type(self).__name__} does not implement describe()")

    def describe_sub_entities(self) -> list[LaunchDescriptionEntity]:
        """Return the entities this one always yields, for introspection."""
        return []

    def describe_conditional_sub_entities(
        self,
    ) -> list[tuple[str, Sequence[LaunchDescriptionEntity]]]:
        """Return (reason, entities) pairs this one yields only in some cases."""
        return []

    def visit(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Act on `context` and return the entities to visit next."""
        return None

    def get_asyncio_future(self) -> asyncio.Future[None] | None:
        """Return a future the service waits on before it may call itself idle, or None."""
        return None
