"""Action client: send goals, follow their feedback and status, cancel them, get their results."""

from __future__ import annotations

import threading
import uuid
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.graph.action.endpoint import ActionEndpoint
from ar4sim.graph.action.goal_status import GoalStatus
from ar4sim.graph.action.server import uuid_bytes, uuid_msg
from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.client import UNBOUNDED_TIMEOUT_S, Client
from ar4sim.graph.clock import Time
from ar4sim.graph.errors import ActionError
from ar4sim.graph.future import Future
from ar4sim.graph.qos import qos_profile_action_status_default, qos_profile_default
from ar4sim.graph.qos import qos_profile_services_default as services_qos
from ar4sim.graph.subscription import Subscription

if TYPE_CHECKING:
    from ar4sim.graph.node import Node

FeedbackCallback = Callable[[Any], Any]


class ClientGoalHandle:
    """One goal as the client sees it."""

    def __init__(self, client: ActionClient, goal_id: bytes, accepted: bool, stamp: Time) -> None:
        self._client = client
        self.goal_id = goal_id
        self.accepted = accepted
        self.stamp = stamp
        self.status = GoalStatus.ACCEPTED if accepted else GoalStatus.UNKNOWN
        self._result_future: Future[Any] | None = None
        self._lock = threading.Lock()

    @property
    def goal_id_msg(self) -> Any:
        """Return the goal id as a unique_identifier_msgs/msg/UUID."""
        return uuid_msg(self._client._store, self.goal_id)

    def get_result_async(self) -> Future[Any]:
        """Return a Future of the GetResult response (`.status`, `.result`)."""
        with self._lock:
            if self._result_future is None:
                self._result_future = self._client._get_result_async(self)
            return self._result_future

    def get_result(self, timeout_s: float | None = None) -> Any:
        """Block until the goal finished; return the GetResult response."""
        future = self.get_result_async()
        if not future.wait(timeout_s):
            raise ActionError(
                f"goal {self.goal_id.hex()} of {self._client.action_name} did not finish "
                f"within {timeout_s} s"
            )
        return future.result()

    def cancel_goal_async(self) -> Future[Any]:
        """Ask the server to cancel this goal; return a Future of the CancelGoal response."""
        return self._client._cancel_goal_async(self)

    def cancel_goal(self, timeout_s: float = 10.0) -> Any:
        """Ask the server to cancel this goal; return the CancelGoal response."""
        future = self.cancel_goal_async()
        if not future.wait(timeout_s):
            raise ActionError(f"cancel of goal {self.goal_id.hex()} got no answer")
        return future.result()


class ActionClient(ActionEndpoint):
    """Client of one action (rclpy's ActionClient)."""

    def __init__(
        self,
        node: Node,
        action_type: Any,
        action_name: str,
        *,
        callback_group: CallbackGroup | None = None,
    ) -> None:
        super().__init__(node, action_type, action_name)
        group = callback_group or node.default_callback_group
        self.callback_group = group
        prefix = f"{self.action_name}/_action"
        self._send_goal = Client(
            node, self._desc.send_goal.name, f"{prefix}/send_goal", services_qos, group
        )
        self._cancel = Client(
            node, self._desc.cancel_goal.name, f"{prefix}/cancel_goal", services_qos, group
        )
        self._get_result = Client(
            node,
            self._desc.get_result.name,
            f"{prefix}/get_result",
            services_qos,
            group,
            query_timeout_s=UNBOUNDED_TIMEOUT_S,
        )
        self._feedback_callbacks: dict[bytes, FeedbackCallback] = {}
        self._handles: dict[bytes, ClientGoalHandle] = {}
        self._lock = threading.Lock()
        self._feedback_sub = Subscription(
            node,
            self._desc.feedback_message,
            f"{prefix}/feedback",
            self._on_feedback,
            qos_profile_default,
            group,
        )
        self._status_sub = Subscription(
            node, self._desc.status, f"{prefix}/status", self._on_status,
            qos_profile_action_status_default, group, direct=True,
        )  # fmt: skip
        # The entities the action is made of, tracked by the node and destroyed with the client.
        self._endpoints: tuple[Client | Subscription, ...] = (
            self._send_goal,
            self._cancel,
            self._get_result,
            self._feedback_sub,
            self._status_sub,
        )
        for entity in self._endpoints:
            node._track(entity)
        self._destroyed = False

    # -- readiness -----------------------------------------------------------------------------

    def server_is_ready(self) -> bool:
        """Return whether a server of this action is in the graph."""
        return self.node.context.graph.wait_for_action_server(self.action_name, 0.0)

    def wait_for_server(self, timeout_s: float | None = None) -> bool:
        """Wait until a server is in the graph; return False after `timeout_s`."""
        graph = self.node.context.graph
        return graph.wait_for_action_server(
            self.action_name, 1e9 if timeout_s is None else timeout_s
        )

    # -- goals ---------------------------------------------------------------------------------

    def send_goal_async(
        self,
        goal: Any,
        feedback_callback: FeedbackCallback | None = None,
        goal_uuid: Any = None,
    ) -> Future[ClientGoalHandle]:
        """Send `goal`; return a Future of its ClientGoalHandle (check `.accepted`).

        `feedback_callback(feedback_message)` runs in the executor for each feedback of the goal.
        """
        if getattr(goal, "__msgtype__", None) != self._desc.goal:
            raise ActionError(
                f"action {self.action_name} takes a {self._desc.goal}, got "
                f"{getattr(goal, '__msgtype__', type(goal).__name__)}"
            )
        goal_id = uuid_bytes(goal_uuid) if goal_uuid is not None else uuid.uuid4().bytes
        if feedback_callback is not None:
            with self._lock:
                self._feedback_callbacks[goal_id] = feedback_callback
        request = self._store.new(
            self._desc.send_goal.request, goal_id=uuid_msg(self._store, goal_id), goal=goal
        )
        future: Future[ClientGoalHandle] = Future()

        def on_response(response_future: Future[Any]) -> None:
            error = response_future.exception()
            if error is not None:
                self._forget_goal(goal_id)
                future.set_exception(error)
                return
            response: Any = response_future.result()
            handle = ClientGoalHandle(
                self, goal_id, bool(response.accepted), Time.from_msg(response.stamp)
            )
            if handle.accepted:
                with self._lock:
                    self._handles[goal_id] = handle
            else:
                self._forget_goal(goal_id)
            future.set_result(handle)

        self._send_goal.call_async(request).add_done_callback(on_response)
        return future

    def send_goal(
        self,
        goal: Any,
        feedback_callback: FeedbackCallback | None = None,
        timeout_s: float | None = None,
    ) -> Any:
        """Send `goal` and block until it finished; return the GetResult response."""
        future = self.send_goal_async(goal, feedback_callback)
        if not future.wait(timeout_s):
            raise ActionError(f"action {self.action_name}: no answer to the goal")
        handle = future.result()
        if handle is None or not handle.accepted:
            raise ActionError(f"action {self.action_name}: the goal was rejected")
        return handle.get_result(timeout_s)

    def _forget_goal(self, goal_id: bytes) -> None:
        with self._lock:
            self._feedback_callbacks.pop(goal_id, None)
            self._handles.pop(goal_id, None)

    def _get_result_async(self, handle: ClientGoalHandle) -> Future[Any]:
        request = self._store.new(self._desc.get_result.request, goal_id=handle.goal_id_msg)
        future = self._get_result.call_async(request)

        def on_result(done: Future[Any]) -> None:
            response = done.result() if done.exception() is None else None
            if response is not None:
                handle.status = GoalStatus(int(response.status))
            self._forget_goal(handle.goal_id)

        future.add_done_callback(on_result)
        return future

    def _cancel_goal_async(self, handle: ClientGoalHandle) -> Future[Any]:
        info = self._store.new(
            "action_msgs/msg/GoalInfo", goal_id=handle.goal_id_msg, stamp=Time().to_msg()
        )
        request = self._store.new(self._desc.cancel_goal.request, goal_info=info)
        return self._cancel.call_async(request)

    # -- topics --------------------------------------------------------------------------------

    def _on_feedback(self, msg: Any) -> None:
        callback = self._feedback_callbacks.get(uuid_bytes(msg.goal_id))
        if callback is not None:
            callback(msg)

    def _on_status(self, msg: Any) -> None:
        with self._lock:
            for status in msg.status_list:
                handle = self._handles.get(uuid_bytes(status.goal_info.goal_id))
                if handle is not None:
                    handle.status = GoalStatus(int(status.status))

    def destroy(self) -> None:
        """Leave the graph."""
        if self._destroyed:
            return
        self._destroyed = True
        for entity in self._endpoints:
            entity.destroy()
