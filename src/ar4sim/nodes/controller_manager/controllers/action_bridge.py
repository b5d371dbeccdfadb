"""An action server whose goals a controller executes in its update loop.

The server checks each goal request with `check` (a reason string rejects it), hands an accepted
goal to the controller with `start` (which returns the controller's `GoalHandle`), and then, at
the controller's `action_monitor_rate`, forwards the latest feedback and passes a cancel request
to `cancel`: on the Context's wall ticks, one thread for every goal of the process, as a wall
timer per goal runs it in ros2_controllers. The goal's own thread waits for the end: the
controller's outcome becomes the action's (succeeded, aborted or canceled) and its result.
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

        self._node = node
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
        # The monitor's work (feedback, a cancel request) runs on the process's wall ticks, as
        # ros2_controllers run it on a wall timer; this thread only waits for the goal's end.
        watch = _GoalWatch(self, goal_handle, handle)
        tick = self._node.context.wall_ticks.every(period_s, watch.tick,
                                                   f"{self.server.action_name} monitor")
        try:
            handle.done.wait()
        finally:
            tick.cancel()
        status = handle.status
        if status is GoalStatus.SUCCEEDED:
            goal_handle.succeed()
        elif status is GoalStatus.CANCELED and goal_handle.is_cancel_requested:
            goal_handle.canceled()
        else:
            # preempted or canceled by the controller itself: the client sees an abort
            goal_handle.abort()
        return self._result(handle.result)


class _GoalWatch:
    """One executing goal's monitor tick: the latest feedback out, a cancel request passed on."""

    __slots__ = ("_bridge", "_goal_handle", "_handle", "_cancel_sent")

    def __init__(self, bridge: ActionBridge, goal_handle: Any,
                 handle: GoalHandle[Any, Any, Any]) -> None:
        self._bridge = bridge
        self._goal_handle = goal_handle
        self._handle = handle
        self._cancel_sent = False

    def tick(self) -> None:
        if self._handle.done.is_set():
            return  # the goal's thread reports the end: no feedback after it
        bridge = self._bridge
        if self._goal_handle.is_cancel_requested and not self._cancel_sent:
            bridge._cancel(self._handle)
            self._cancel_sent = True
            return
        fb = self._handle.take_feedback()
        if fb is not None and bridge._feedback is not None:
            self._goal_handle.publish_feedback(bridge._feedback(fb))
