"""An action server whose goals a controller executes in its update loop.

The server checks each goal request with `check` (a reason string rejects it), hands an accepted
goal to the controller with `start` (which returns the controller's `GoalHandle`), and then, at
the controller's `action_monitor_rate`, forwards the latest feedback and watches for the end:
the controller's outcome becomes the action's (succeeded, aborted or canceled) and its result.
A cancel request is passed to `cancel`.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from ar4sim.control.goal_handle import GoalHandle, GoalStatus


class ActionBridge:
    """The graph side of one controller action."""

    def __init__(
        self,
        node: Any,
        action_type: str,
        name: str,
        *,
        check: Callable[[Any], str | None],
        start: Callable[[Any], GoalHandle[Any, Any, Any]],
        cancel: Callable[[GoalHandle[Any, Any, Any]], None],
        feedback: Callable[[Any], Any] | None,
        result: Callable[[Any], Any],
        monitor_rate_hz: Callable[[], float],
    ) -> None:
        from ar4sim.graph import ReentrantCallbackGroup
        from ar4sim.graph.action import ActionServer

        self._check = check
        self._start = start
        self._cancel = cancel
        self._feedback = feedback
        self._result = result
        self._rate = monitor_rate_hz
        self._running = 0
        self._idle = threading.Condition()
        # reentrant: a new goal (preempting) must be taken while the old goal's execute waits
        self.server = ActionServer(
            node, action_type, name, self._execute, callback_group=ReentrantCallbackGroup(),
            goal_callback=self._on_goal, cancel_callback=self._on_cancel,
        )

    def _on_goal(self, goal_request: Any) -> Any:
        from ar4sim.graph.action import GoalResponse

        return GoalResponse.REJECT if self._check(goal_request) else GoalResponse.ACCEPT

    def _on_cancel(self, goal_handle: Any) -> Any:
        from ar4sim.graph.action import CancelResponse

        return CancelResponse.ACCEPT

    def wait_idle(self, timeout_s: float) -> bool:
        """Wait until no goal is executing; return False after `timeout_s`."""
        with self._idle:
            return self._idle.wait_for(lambda: self._running == 0, timeout_s)

    def _execute(self, goal_handle: Any) -> Any:
        with self._idle:
            self._running += 1
        try:
            return self._follow(goal_handle)
        finally:
            with self._idle:
                self._running -= 1
                self._idle.notify_all()

    def _follow(self, goal_handle: Any) -> Any:
        handle = self._start(goal_handle.request)
        period_s = 1.0 / max(self._rate(), 0.1)
        cancel_sent = False
        while not handle.done.wait(period_s):
            if goal_handle.is_cancel_requested and not cancel_sent:
                self._cancel(handle)
                cancel_sent = True
                continue
            fb = handle.take_feedback()
            if fb is not None and self._feedback is not None:
                goal_handle.publish_feedback(self._feedback(fb))
        status = handle.status
        if status is GoalStatus.SUCCEEDED:
            goal_handle.succeed()
        elif status is GoalStatus.CANCELED and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        else:
            # preempted or canceled by the controller itself: the client sees an abort
            goal_handle.abort()
        return self._result(handle.result)
