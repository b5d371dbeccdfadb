"""Answer an action whose execution completed (its future, if any, is done)."""

from __future__ import annotations

from typing import Any

from ar4sim.launch.action import Action
from ar4sim.launch.event_handlers.on_action_event_base import OnActionEventBase, TargetAction
from ar4sim.launch.events.execution_complete import ExecutionComplete


class OnExecutionComplete(OnActionEventBase):
    """On `ExecutionComplete` of `target_action` (any if None) visit `on_completion`, or call it.

    `on_completion` is an action, a list of actions, or a function (event, context) -> entities.
    """

    def __init__(
        self, *, target_action: TargetAction = None, on_completion: Any, **kwargs: Any
    ) -> None:
        super().__init__(
            action_matcher=target_action,
            on_event=on_completion,
            target_event_cls=ExecutionComplete,
            target_action_cls=Action,
            **kwargs,
        )
        self.on_completion = on_completion
