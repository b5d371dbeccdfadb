"""The shared part of handlers that answer one kind of process event, optionally for one action."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from ar4sim.launch.action import Action
from ar4sim.launch.event_handler import BaseEventHandler
from ar4sim.launch.events.process_events import RunningProcessEvent

if TYPE_CHECKING:
    from ar4sim.launch.event import Event

TargetAction = Action | Callable[[Action], bool] | None


class OnActionEventBase(BaseEventHandler):
    """Matches `event_type` events of `target_action` (or that pass it, when it is callable)."""

    def __init__(
        self,
        *,
        event_type: type[RunningProcessEvent],
        target_action: TargetAction,
        handle_once: bool = False,
    ) -> None:
        self.target_action = target_action

        def matcher(event: Event) -> bool:
            if not isinstance(event, event_type):
                return False
            if target_action is None:
                return True
            if isinstance(target_action, Action):
                return event.action is target_action
            return bool(target_action(event.action))

        super().__init__(matcher=matcher, handle_once=handle_once)

    def _target_text(self) -> str:
        if self.target_action is None:
            return "any process"
        if isinstance(self.target_action, Action):
            return self.target_action.describe()
        return "a matching process"
