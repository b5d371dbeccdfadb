"""OnStateTransition: visit entities when a lifecycle node of the launch makes a transition."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ar4sim.launch.event import Event
from ar4sim.launch.event_handler import EventHandler
from ar4sim.launch.launch_ros.actions.lifecycle_node import LifecycleNode
from ar4sim.launch.launch_ros.events.lifecycle.state_transition import StateTransition


class OnStateTransition(EventHandler):
    """Handle StateTransition events that match every criterion given (None: any).

    A `matcher` given replaces the criteria altogether.
    """

    def __init__(
        self,
        *,
        entities: Any,
        target_lifecycle_node: LifecycleNode | None = None,
        transition: str | None = None,
        start_state: str | None = None,
        goal_state: str | None = None,
        matcher: Callable[[Event], bool] | None = None,
        **kwargs: Any,
    ) -> None:
        if not isinstance(target_lifecycle_node, LifecycleNode | None):
            raise RuntimeError(
                "OnStateTransition requires a 'LifecycleNode' action as the target, got "
                f"{type(target_lifecycle_node).__name__}"
            )
        wanted = {"transition": transition, "start_state": start_state, "goal_state": goal_state}

        def criteria(event: Event) -> bool:
            if not isinstance(event, StateTransition):
                return False
            if target_lifecycle_node is not None and event.action is not target_lifecycle_node:
                return False
            return all(v is None or getattr(event, k) == v for k, v in wanted.items())

        super().__init__(matcher=matcher or criteria, entities=entities, **kwargs)
        self.__target = target_lifecycle_node

    @property
    def handler_description(self) -> str:
        """Return what the handler does."""
        return "<actions>"

    @property
    def matcher_description(self) -> str:
        """Return what the handler matches."""
        if self.__target is None:
            return "event == StateTransition"
        return (
            f"event == StateTransition and event.action == LifecycleNode({hex(id(self.__target))})"
        )
