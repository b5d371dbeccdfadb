"""Answer a process (or embedded node) that exited with entities or a function."""

from __future__ import annotations

from typing import Any

from ar4sim.launch.event_handlers.on_action_event_base import OnActionEventBase, TargetAction
from ar4sim.launch.events.process_events import ProcessExited


class OnProcessExit(OnActionEventBase):
    """On `ProcessExited` of `target_action` (any if None) visit `on_exit`, or call it.

    `on_exit` is an action, a list of actions, or a function (event, context) -> entities.
    """

    def __init__(self, *, target_action: TargetAction = None, on_exit: Any, **kwargs: Any) -> None:
        from ar4sim.launch.actions.execute_local import ExecuteLocal

        super().__init__(
            action_matcher=target_action,
            on_event=on_exit,
            target_event_cls=ProcessExited,
            target_action_cls=ExecuteLocal,
            **kwargs,
        )
        self.on_exit = on_exit
