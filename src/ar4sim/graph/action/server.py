"""Action server: three services and two topics with ROS 2 goal semantics (rclpy's ActionServer).

`send_goal` asks `goal_callback` (accept or reject), then `handle_accepted_callback` (default:
execute at once); `execute_callback(goal_handle)` runs in the executor and returns the result.
`cancel_goal` asks `cancel_callback` per goal; `get_result` is answered when the goal finishes
and the result is kept for `result_timeout` seconds. Every change is published on the status
topic (transient-local, depth 1).
"""

from __future__ import annotations

import collections
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.graph.action.endpoint import ActionEndpoint
from ar4sim.graph.action.goal_status import (
    CancelResponse,
    CancelReturnCode,
    GoalEvent,
    GoalResponse,
    GoalStatus,
    transition,
)
from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.clock import Time
from ar4sim.graph.errors import ActionError
from ar4sim.graph.publisher import Publisher
from ar4sim.graph.qos import qos_profile_action_status_default, qos_profile_default
from ar4sim.graph.qos import qos_profile_services_default as services_qos
from ar4sim.graph.service import Responder, Service
from ar4sim.graph.subscription import should_warn

if TYPE_CHECKING:
    from ar4sim.graph.node import Node

DEFAULT_RESULT_TIMEOUT_S = 10.0
"""How long a finished goal is kept, counted as rcl_action counts it: from the goal's acceptance
stamp, on the server node's clock (sim time when the node has use_sim_time). rcl_action's
default options hold 10 s (15 minutes in old releases), which the C++ servers this stands in for
(the controllers', move_group's) use; rclpy's ActionServer keeps its own 900 s
(`ar4sim.rclpy.action`). A server that finishes goals back to back lists this many seconds of
them in every status message.
"""


def uuid_bytes(msg: Any) -> bytes:
    """Return the 16 bytes of a unique_identifier_msgs/msg/UUID."""
    return bytes(bytearray(msg.uuid))


def uuid_msg(store: Any, goal_id: bytes) -> Any:
    """Return a unique_identifier_msgs/msg/UUID holding `goal_id`."""
    import numpy as np

    return store.new(
        "unique_identifier_msgs/msg/UUID", uuid=np.frombuffer(goal_id, dtype=np.uint8).copy()
    )


def default_goal_callback(_goal: Any) -> GoalResponse:
    """Accept every goal."""
    return GoalResponse.ACCEPT


def default_cancel_callback(_goal_handle: ServerGoalHandle) -> CancelResponse:
    """Refuse every cancel request (rclpy's default)."""
    return CancelResponse.REJECT


def default_handle_accepted_callback(goal_handle: ServerGoalHandle) -> None:
    """Execute an accepted goal at once."""
    goal_handle.execute()


class ServerGoalHandle:
    """One goal as the server sees it: its request, state, feedback and result."""

    def __init__(self, server: ActionServer, goal_id: bytes, request: Any, stamp: Time) -> None:
        self._server = server
        self.goal_id = goal_id
        self.request = request
        self.stamp = stamp
        self._status = GoalStatus.ACCEPTED
        self._lock = threading.RLock()
        self._result: Any = None
        self._result_ready = False
        self._in_execute = False
        self._waiters: list[Responder] = []
        # Every status message lists every goal the server keeps (finished ones for the result
        # timeout): each goal's entry is built once per state, not once per status message.
        self._info: Any = None
        self._status_entry: tuple[GoalStatus, Any] | None = None

    @property
    def goal_id_msg(self) -> Any:
        """Return the goal id as a unique_identifier_msgs/msg/UUID."""
        return uuid_msg(self._server._store, self.goal_id)

    def goal_info(self) -> Any:
        """Return the goal's action_msgs/msg/GoalInfo (id and acceptance stamp), made once.

        The server's own messages share it, as every message of this process is shared with
        its local subscribers: nobody may modify a message that was sent.
        """
        if self._info is None:
            self._info = self._server._store.new(
                "action_msgs/msg/GoalInfo",
                goal_id=self.goal_id_msg,
                stamp=self.stamp.to_msg(),
            )
        return self._info

    def status_entry(self) -> Any:
        """Return the goal's action_msgs/msg/GoalStatus as it stands, made once per state."""
        status = self._status
        entry = self._status_entry
        if entry is None or entry[0] is not status:
            entry = self._status_entry = (
                status,
                self._server._store.new(
                    "action_msgs/msg/GoalStatus", goal_info=self.goal_info(), status=int(status)
                ),
            )
        return entry[1]

    @property
    def status(self) -> GoalStatus:
        """Return the goal's state."""
        return self._status

    @property
    def is_active(self) -> bool:
        """Return whether the goal is accepted, executing or canceling."""
        return self._status.is_active

    @property
    def is_cancel_requested(self) -> bool:
        """Return whether a cancel request was accepted for this goal."""
        return self._status == GoalStatus.CANCELING

    def _update(self, event: GoalEvent, result: Any = None) -> None:
        with self._lock:
            self._status = transition(self._status, event)
            if self._status.is_terminal and (result is not None or not self._in_execute):
                self._set_result(result)
        self._server._publish_status()

    def execute(self, execute_callback: Callable[[ServerGoalHandle], Any] | None = None) -> None:
        """Start executing: the executor runs `execute_callback` (default: the server's)."""
        self._update(GoalEvent.EXECUTE)
        self._server._schedule(
            lambda: self._server._run_execute(
                self, execute_callback or self._server.execute_callback
            )
        )

    def publish_feedback(self, feedback: Any) -> None:
        """Publish `feedback` (the action's Feedback message) for this goal."""
        self._server._publish_feedback(self, feedback)

    def succeed(self, result: Any = None) -> None:
        """Finish as SUCCEEDED (with `result`, or the execute callback's return value)."""
        self._update(GoalEvent.SUCCEED, result)

    def abort(self, result: Any = None) -> None:
        """Finish as ABORTED."""
        self._update(GoalEvent.ABORT, result)

    def canceled(self, result: Any = None) -> None:
        """Finish as CANCELED (after a cancel request was accepted)."""
        self._update(GoalEvent.CANCELED, result)

    def _set_result(self, result: Any) -> None:
        server = self._server
        if result is None or getattr(result, "__msgtype__", None) != server._desc.result:
            if result is not None:
                server.node.get_logger().warning(
                    f"action {server.action_name}: result of type "
                    f"{getattr(result, '__msgtype__', type(result).__name__)} ignored, "
                    f"expected {server._desc.result}"
                )
            result = server._store.new(server._desc.result)
        with self._lock:
            if self._result_ready:
                return
            self._result, self._result_ready = result, True
            waiters, self._waiters = self._waiters, []
        for responder in waiters:
            server._answer_result(responder, self)
        server._goal_done()

    def _add_waiter(self, responder: Responder) -> None:
        with self._lock:
            if not self._result_ready:
                self._waiters.append(responder)
                return
        self._server._answer_result(responder, self)


class ActionServer(ActionEndpoint):
    """Serves one action: goals, feedback, cancel, results and status."""

    def __init__(
        self,
        node: Node,
        action_type: Any,
        action_name: str,
        execute_callback: Callable[[ServerGoalHandle], Any],
        *,
        callback_group: CallbackGroup | None = None,
        goal_callback: Callable[[Any], GoalResponse] = default_goal_callback,
        handle_accepted_callback: Callable[
            [ServerGoalHandle], None
        ] = default_handle_accepted_callback,
        cancel_callback: Callable[[ServerGoalHandle], CancelResponse] = default_cancel_callback,
        result_timeout: float = DEFAULT_RESULT_TIMEOUT_S,
    ) -> None:
        super().__init__(node, action_type, action_name)
        self.execute_callback = execute_callback
        self.goal_callback = goal_callback
        self.handle_accepted_callback = handle_accepted_callback
        self.cancel_callback = cancel_callback
        self.result_timeout = result_timeout
        self.callback_group = callback_group or node.default_callback_group
        self._destroyed = False
        self._goals: dict[bytes, ServerGoalHandle] = {}
        self._goals_lock = threading.RLock()
        self.duplicate_goal_ids = 0
        self._work: collections.deque[Callable[[], Any]] = collections.deque()
        prefix = f"{self.action_name}/_action"
        group = self.callback_group
        self._services = [
            Service(node, self._desc.send_goal.name, f"{prefix}/send_goal",
                    self._on_send_goal, services_qos, group),
            Service(node, self._desc.cancel_goal.name, f"{prefix}/cancel_goal",
                    self._on_cancel, services_qos, group),
            # Answered on arrival (it only files a waiter): a request dropped from a full
            # queue while the executor is busy would leave its client without the goal's end.
            Service(node, self._desc.get_result.name, f"{prefix}/get_result",
                    self._on_get_result, services_qos, group, deferred=True, direct=True),
        ]  # fmt: skip
        self._feedback_pub = Publisher(
            node, self._desc.feedback_message, f"{prefix}/feedback", qos_profile_default
        )
        self._status_pub = Publisher(
            node, self._desc.status, f"{prefix}/status", qos_profile_action_status_default
        )
        # The entities the action is made of, tracked by the node and destroyed with the server.
        self._endpoints: tuple[Service | Publisher, ...] = (
            *self._services,
            self._feedback_pub,
            self._status_pub,
        )
        for entity in self._endpoints:
            node._track(entity)
        node._track(self)
        # As rcl_action's expire timer: on the node's clock, set to fire when the next finished
        # goal expires, canceled while none is finished (so an idle server never wakes).
        self._expiry_timer = node.create_timer(
            max(result_timeout, 1e-9), self._expire, callback_group=group, autostart=False
        )

    # -- executor side -------------------------------------------------------------------------

    def _schedule(self, work: Callable[[], Any]) -> None:
        self._work.append(work)
        self.node._notify(self)

    def _take(self) -> Callable[[], Any] | None:
        try:
            return self._work.popleft()
        except IndexError:
            return None

    def _pending(self) -> int:
        return len(self._work)

    def _run_execute(
        self, handle: ServerGoalHandle, callback: Callable[[ServerGoalHandle], Any]
    ) -> None:
        handle._in_execute = True
        result: Any = None
        try:
            result = callback(handle)
        finally:
            handle._in_execute = False
            if handle.is_active:
                self.node.get_logger().warning(
                    f"action {self.action_name}: the execute callback returned without "
                    "succeed/abort/canceled; the goal is aborted"
                )
                handle.abort(result)
            else:
                handle._set_result(result)

    # -- services ------------------------------------------------------------------------------

    def _on_send_goal(self, request: Any, response: Any) -> Any:
        goal_id = uuid_bytes(request.goal_id)
        now = self.node.get_clock().now()
        with self._goals_lock:
            duplicate = goal_id in self._goals
        if duplicate:
            self.duplicate_goal_ids += 1
            # A peer resending one id in a loop must not flood the log: a handful of lines.
            if should_warn(self.duplicate_goal_ids):
                self.node.get_logger().error(
                    f"action {self.action_name}: goal id {goal_id.hex()} is already in use; "
                    f"rejected ({self.duplicate_goal_ids} so far)"
                )
            accepted = False
        else:
            accepted = GoalResponse(self.goal_callback(request.goal)) == GoalResponse.ACCEPT
        response.accepted = accepted
        response.stamp = now.to_msg()
        if accepted:
            handle = ServerGoalHandle(self, goal_id, request.goal, now)
            with self._goals_lock:
                self._goals[goal_id] = handle
            self._publish_status()
            # After the response is on its way, as rclpy does.
            self._schedule(lambda: self.handle_accepted_callback(handle))
        return response

    def _on_cancel(self, request: Any, response: Any) -> Any:
        info = request.goal_info
        goal_id = uuid_bytes(info.goal_id)
        stamp_ns = int(info.stamp.sec) * 1_000_000_000 + int(info.stamp.nanosec)
        any_goal = goal_id == bytes(16)
        with self._goals_lock:
            goals = list(self._goals.values())
        candidates: list[ServerGoalHandle] = []
        code = CancelReturnCode.ERROR_NONE
        if not any_goal:
            handle = self._goals.get(goal_id)
            if handle is None:
                code = CancelReturnCode.ERROR_UNKNOWN_GOAL_ID
            elif not handle.is_active:
                code = CancelReturnCode.ERROR_GOAL_TERMINATED
            else:
                candidates.append(handle)
        if any_goal or stamp_ns:
            for handle in goals:
                if handle in candidates or not handle.is_active:
                    continue
                if (any_goal and not stamp_ns) or handle.stamp.nanoseconds <= stamp_ns:
                    candidates.append(handle)
        canceling = []
        for handle in candidates:
            if handle.status == GoalStatus.CANCELING:
                canceling.append(handle)
                continue
            if CancelResponse(self.cancel_callback(handle)) == CancelResponse.ACCEPT:
                try:
                    handle._update(GoalEvent.CANCEL_GOAL)
                except ActionError:
                    continue  # finished meanwhile
                canceling.append(handle)
        if candidates and not canceling:
            code = CancelReturnCode.ERROR_REJECTED
        response.return_code = int(code)
        response.goals_canceling = [h.goal_info() for h in canceling]
        return response

    def _on_get_result(self, request: Any, responder: Responder) -> None:
        goal_id = uuid_bytes(request.goal_id)
        with self._goals_lock:
            handle = self._goals.get(goal_id)
        if handle is None:
            response = self._store.new(self._desc.get_result.response)
            response.status = int(GoalStatus.UNKNOWN)
            responder.respond(response)
            return
        handle._add_waiter(responder)

    def _answer_result(self, responder: Responder, handle: ServerGoalHandle) -> None:
        response = self._store.new(self._desc.get_result.response)
        response.status = int(handle.status)
        response.result = handle._result
        try:
            responder.respond(response)
        except Exception:
            self.node.get_logger().error(
                f"action {self.action_name}: could not send a result", exc_info=True
            )

    # -- topics --------------------------------------------------------------------------------

    def _publish_status(self) -> None:
        with self._goals_lock:
            handles = list(self._goals.values())
        statuses = [h.status_entry() for h in handles]
        if not self._destroyed:
            self._status_pub.publish(self._store.new(self._desc.status, status_list=statuses))

    def _publish_feedback(self, handle: ServerGoalHandle, feedback: Any) -> None:
        if getattr(feedback, "__msgtype__", None) != self._desc.feedback:
            raise ActionError(
                f"action {self.action_name} publishes {self._desc.feedback} feedback, got "
                f"{getattr(feedback, '__msgtype__', type(feedback).__name__)}"
            )
        self._feedback_pub.publish(
            self._store.new(
                self._desc.feedback_message, goal_id=handle.goal_info().goal_id, feedback=feedback
            )
        )

    def _expire(self) -> None:
        now_ns = self._expiry_timer.clock.now_ns()
        timeout_ns = round(self.result_timeout * 1e9)
        with self._goals_lock:
            expired = [
                gid for gid, h in self._goals.items()
                if h._result_ready and now_ns - h.stamp.nanoseconds > timeout_ns
            ]  # fmt: skip
            for gid in expired:
                del self._goals[gid]
        self._goal_done()
        if expired:
            self._publish_status()

    def _goal_done(self) -> None:
        """Set the expire timer to the next finished goal's expiry (rcl_action's recalculation).

        Called when a goal gets its result and after each expiry pass. Counted from each goal's
        acceptance stamp, so a goal that ran longer than the timeout expires at the next pass:
        its client asked for the result on acceptance, as action clients do.
        """
        timer = self._expiry_timer
        now_ns = timer.clock.now_ns()
        timeout_ns = round(self.result_timeout * 1e9)
        with self._goals_lock:
            finished = [h.stamp.nanoseconds for h in self._goals.values() if h._result_ready]
        if not finished:
            timer.cancel()
            return
        # A timer's period must be positive: "due now" is the smallest one.
        timer.timer_period_ns = max(1, timeout_ns - (now_ns - min(finished)))
        timer.reset()

    @property
    def malformed_requests(self) -> int:
        """Return how many unreadable requests its three services refused with an error reply."""
        return sum(service.malformed_requests for service in self._services)

    def goal_handles(self) -> list[ServerGoalHandle]:
        """Return the goals the server knows (active ones and kept results)."""
        with self._goals_lock:
            return list(self._goals.values())

    def destroy(self) -> None:
        """Stop serving the action and leave the graph."""
        if self._destroyed:
            return
        self._destroyed = True
        self._expiry_timer.destroy()
        for entity in self._endpoints:
            entity.destroy()
        self.node._forget(self)

