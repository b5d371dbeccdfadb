"""The base class of conditions: an action runs only when its condition evaluates true."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext


class Condition:
    """A predicate over the launch context, evaluated when the action is visited.

    Without a predicate the condition is false, as in ROS 2; subclasses override `evaluate`.
    """

    def __init__(self, *, predicate: Callable[[LaunchContext], bool] | None = None) -> None:
        self._predicate = predicate

    def describe(self) -> str:
        """Return a readable form of the condition without evaluating it."""
        return f"{type(self).__name__}()"

    def evaluate(self, context: LaunchContext) -> bool:
        """Return whether the condition holds in `context` (False when there is no predicate)."""
        if self._predicate is None:
            return False
        return self._predicate(context)
