"""ActionServer (rclpy's) over the graph's: rosidl goals, feedback and results at the boundary.

An `async def` execute callback runs to its end in the executor's thread, blocking on what it
awaits (service and action futures complete without the executor).
"""

from __future__ import annotations

import inspect
import threading
from collections.abc import Callable
from typing import Any

from ar4sim.graph.action import server as graph_server
from ar4sim.graph.action.goal_status import CancelResponse, GoalResponse
from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.rclpy.impl.convert import from_store, to_store, type_name_of
from ar4sim.rclpy.impl.futures import drive
from ar4sim.rclpy.qos import QoSProfile, qos_profile_action_status_default
from ar4sim.rclpy.qos import qos_profile_services_default as services_qos

__all__ = ["ActionServer", "CancelResponse", "GoalResponse", "ServerGoalHandle"]


def default_goal_callback(goal_request: Any) -> GoalResponse:
    """Accept every goal."""
    return GoalResponse.ACCEPT


def default_handle_accepted_callback(goal_handle: ServerGoalHandle) -> None:
    """Execute an accepted goal at once."""
    goal_handle.execute()


def default_cancel_callback(cancel_request: Any) -> CancelResponse:
    """Refuse every cancel request."""
    return CancelResponse.REJECT


class ServerGoalHandle:
    """One goal as the server sees it (rosidl request, feedback and result)."""

    def __init__(self, server: ActionServer, handle: graph_server.ServerGoalHandle) -> None:
        self._server = server
        self._handle = handle
        self._request = from_store(server._action_type.Goal, handle.request)

    @property
    def request(self) -> Any:
        """Return the goal message."""
        return self._request

    @property
    def goal_id(self) -> Any:
        """Return the goal id (a unique_identifier_msgs/msg/UUID message)."""
        from ar4sim.rclpy.impl.convert import interface_class

        return from_store(
            interface_class("unique_identifier_msgs/msg/UUID"), self._handle.goal_id_msg
        )

    @property
    def is_active(self) -> bool:
        """Return whether the goal is accepted, executing or canceling."""
        return self._handle.is_active

    @property
    def is_cancel_requested(self) -> bool:
        """Return whether a cancel request was accepted."""
        return self._handle.is_cancel_requested

    @property
    def status(self) -> int:
        """Return the action_msgs/msg/GoalStatus value of the goal."""
        return int(self._handle.status)

    def execute(self, execute_callback: Callable[[ServerGoalHandle], Any] | None = None) -> None:
        """Start executing the goal with `execute_callback` (default: the server's)."""
        callback = execute_callback or self._server._execute_callback
        self._handle.execute(lambda _h: self._server._run_execute(self, callback))

    def publish_feedback(self, feedback: Any) -> None:
        """Publish `feedback` (the action's Feedback message) for this goal."""
        if not isinstance(feedback, self._server._action_type.Feedback):
            raise TypeError(f"Expected {self._server._action_type.Feedback}, got {type(feedback)}")
        self._handle.publish_feedback(to_store(feedback, self._server._store))

    def succeed(self) -> None:
        """Finish as SUCCEEDED (the execute callback's return value is the result)."""
        self._handle.succeed()

    def abort(self) -> None:
        """Finish as ABORTED."""
        self._handle.abort()

    def canceled(self) -> None:
        """Finish as CANCELED."""
        self._handle.canceled()

    def destroy(self) -> None:
        """Forget the goal."""


class ActionServer:
    """Serves one action: goals, feedback, cancel, results and status."""

    def __init__(
        self,
        node: Any,
        action_type: Any,
        action_name: str,
        execute_callback: Callable[[ServerGoalHandle], Any],
        *,
        callback_group: CallbackGroup | None = None,
        goal_callback: Callable[[Any], GoalResponse] = default_goal_callback,
        handle_accepted_callback: Callable[[ServerGoalHandle], None] = (
            default_handle_accepted_callback
        ),
        cancel_callback: Callable[[Any], CancelResponse] = default_cancel_callback,
        goal_service_qos_profile: QoSProfile = services_qos,
        result_service_qos_profile: QoSProfile = services_qos,
        cancel_service_qos_profile: QoSProfile = services_qos,
        feedback_pub_qos_profile: QoSProfile | None = None,
        status_pub_qos_profile: QoSProfile = qos_profile_action_status_default,
        result_timeout: int = 900,
    ) -> None:
        graph_node = node._graph_node()
        self._node = node
        self._action_type = action_type
        self._store = graph_node.context.store
        self._execute_callback = execute_callback
        self._goal_callback = goal_callback
        self._handle_accepted_callback = handle_accepted_callback
        self._cancel_callback = cancel_callback
        self._handles: dict[bytes, ServerGoalHandle] = {}
        self._lock = threading.Lock()
        self.callback_group = callback_group or graph_node.default_callback_group
        self._server = graph_server.ActionServer(
            graph_node, type_name_of(action_type), action_name, self._graph_execute,
            callback_group=self.callback_group, goal_callback=self._on_goal,
            handle_accepted_callback=self._on_accepted, cancel_callback=self._on_cancel,
            result_timeout=float(result_timeout),
        )  # fmt: skip
        node.add_waitable(self)

    def _wrap(self, handle: graph_server.ServerGoalHandle) -> ServerGoalHandle:
        with self._lock:
            wrapped = self._handles.get(handle.goal_id)
            if wrapped is None:
                wrapped = self._handles[handle.goal_id] = ServerGoalHandle(self, handle)
            return wrapped

    def _on_goal(self, goal: Any) -> GoalResponse:
        answer = self._goal_callback(from_store(self._action_type.Goal, goal))
        return GoalResponse(drive(answer) if inspect.iscoroutine(answer) else answer)

    def _on_accepted(self, handle: graph_server.ServerGoalHandle) -> None:
        self._handle_accepted_callback(self._wrap(handle))

    def _on_cancel(self, handle: graph_server.ServerGoalHandle) -> CancelResponse:
        answer = self._cancel_callback(self._wrap(handle))
        return CancelResponse(drive(answer) if inspect.iscoroutine(answer) else answer)

    def _graph_execute(self, handle: graph_server.ServerGoalHandle) -> Any:
        return self._run_execute(self._wrap(handle), self._execute_callback)

    def _run_execute(self, handle: ServerGoalHandle, callback: Callable[..., Any]) -> Any:
        result = callback(handle)
        if inspect.iscoroutine(result):
            result = drive(result)
        if result is None:
            return None
        if not isinstance(result, self._action_type.Result):
            raise TypeError(f"Expected {self._action_type.Result}, got {type(result)}")
        return to_store(result, self._store)

    def destroy(self) -> None:
        """Stop serving the action and leave the graph."""
        self._server.destroy()
        self._node.remove_waitable(self)
