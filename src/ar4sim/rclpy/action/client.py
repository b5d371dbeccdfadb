"""ActionClient (rclpy's) over the graph's: rosidl goals in, rosidl feedback and results out."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from ar4sim.graph.action import client as graph_client
from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.rclpy.impl.callbacks import run_user_callback
from ar4sim.rclpy.impl.convert import from_store, interface_class, to_store, type_name_of
from ar4sim.rclpy.impl.futures import chain
from ar4sim.rclpy.task import Future

__all__ = ["ActionClient", "ClientGoalHandle"]


class ClientGoalHandle:
    """One goal as the client sees it."""

    def __init__(self, client: ActionClient, handle: graph_client.ClientGoalHandle) -> None:
        self._client = client
        self._handle = handle

    @property
    def goal_id(self) -> Any:
        """Return the goal id (a unique_identifier_msgs/msg/UUID message)."""
        uuid_class = interface_class("unique_identifier_msgs/msg/UUID")
        return from_store(uuid_class, self._handle.goal_id_msg)

    @property
    def stamp(self) -> Any:
        """Return when the server accepted the goal (a builtin_interfaces/msg/Time)."""
        sec, nanosec = divmod(self._handle.stamp.nanoseconds, 1_000_000_000)
        return interface_class("builtin_interfaces/msg/Time")(sec=sec, nanosec=nanosec)

    @property
    def accepted(self) -> bool:
        """Return whether the server accepted the goal."""
        return self._handle.accepted

    @property
    def status(self) -> int:
        """Return the last known action_msgs/msg/GoalStatus value."""
        return int(self._handle.status)

    def get_result_async(self) -> Future[Any]:
        """Return a Future of the GetResult response (`.status`, `.result`)."""
        response = self._client._action_type.Impl.GetResultService.Response
        return chain(self._handle.get_result_async(), lambda r: from_store(response, r))

    def cancel_goal_async(self) -> Future[Any]:
        """Ask the server to cancel this goal; return a Future of the CancelGoal response."""
        response = self._client._action_type.Impl.CancelGoalService.Response
        return chain(self._handle.cancel_goal_async(), lambda r: from_store(response, r))

    def get_result(self) -> Any:
        """Block until the goal finished; return the GetResult response."""
        future = self.get_result_async()
        future.wait()
        return future.result()

    def cancel_goal(self) -> Any:
        """Ask the server to cancel this goal and wait for the answer."""
        future = self.cancel_goal_async()
        future.wait()
        return future.result()


class ActionClient:
    """Client of one action (rclpy's `ActionClient`)."""

    def __init__(
        self,
        node: Any,
        action_type: Any,
        action_name: str,
        *,
        callback_group: CallbackGroup | None = None,
        goal_service_qos_profile: Any = None,
        result_service_qos_profile: Any = None,
        cancel_service_qos_profile: Any = None,
        feedback_sub_qos_profile: Any = None,
        status_sub_qos_profile: Any = None,
    ) -> None:
        self._node = node
        self._action_type = action_type
        self._graph_node = node._graph_node()
        self.callback_group = callback_group or self._graph_node.default_callback_group
        self._client = graph_client.ActionClient(
            self._graph_node, type_name_of(action_type), action_name,
            callback_group=self.callback_group,
        )  # fmt: skip
        self._lock = threading.Lock()
        node.add_waitable(self)

    def send_goal_async(
        self,
        goal: Any,
        feedback_callback: Callable[[Any], Any] | None = None,
        goal_uuid: Any = None,
    ) -> Future[Any]:
        """Send `goal`; return a Future of its ClientGoalHandle (check `.accepted`)."""
        if not isinstance(goal, self._action_type.Goal):
            raise TypeError(f"Expected {self._action_type.Goal}, got {type(goal)}")
        on_feedback = None
        if feedback_callback is not None:
            message = self._action_type.Impl.FeedbackMessage

            def on_feedback(msg: Any) -> None:
                run_user_callback(
                    self._graph_node, feedback_callback, (from_store(message, msg),),
                    self.callback_group,
                )  # fmt: skip

        store = self._graph_node.context.store
        future = self._client.send_goal_async(to_store(goal, store), on_feedback, goal_uuid)
        return chain(future, lambda handle: ClientGoalHandle(self, handle))

    def send_goal(self, goal: Any, **kwargs: Any) -> Any:
        """Send `goal` and block until it finished; return the GetResult response."""
        future = self.send_goal_async(goal, **kwargs)
        future.wait()
        handle = future.result()
        if handle is None or not handle.accepted:
            return None
        return handle.get_result()

    def server_is_ready(self) -> bool:
        """Return whether a server of this action is in the graph."""
        return self._client.server_is_ready()

    def wait_for_server(self, timeout_sec: float | None = None) -> bool:
        """Wait until a server is in the graph or `timeout_sec` passed; return whether ready."""
        return self._client.wait_for_server(timeout_sec)

    def destroy(self) -> None:
        """Leave the graph."""
        self._client.destroy()
        self._node.remove_waitable(self)
