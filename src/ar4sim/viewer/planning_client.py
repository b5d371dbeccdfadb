"""A planning panel's line to one arm's move_group: its actions, services and topics.

Everything here answers later: goals and calls return at once and report through callbacks,
which run on the graph's threads (never the viewer's pose loop). A goal in flight can be
cancelled. Names are relative to the arm's namespace, as RViz's `Move Group Namespace` makes
them: `<ns>/move_action`, `<ns>/execute_trajectory`, `<ns>/compute_ik`,
`<ns>/query_planner_interface`, `<ns>/get_planning_scene`, `<ns>/apply_planning_scene`; topics
`<ns>/display_planned_path`, `<ns>/monitored_planning_scene` and `<ns>/robot_description_semantic`
(transient local), with move_group's parameter of that name where no one publishes the topic.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.viewer.graph_feed import in_namespace
from ar4sim.viewer.planning_requests import EXECUTE_TRAJECTORY, GET_POSITION_IK, MOVE_GROUP
from ar4sim.viewer.service_calls import Done, call_service, guarded

if TYPE_CHECKING:
    from ar4sim.graph import Node

SEMANTIC_TOPIC = "robot_description_semantic"
SEMANTIC_PARAMETER = "robot_description_semantic"
SERVICES = {
    "compute_ik": GET_POSITION_IK,
    "query_planner_interface": "moveit_msgs/srv/QueryPlannerInterfaces",
    "get_planning_scene": "moveit_msgs/srv/GetPlanningScene",
    "apply_planning_scene": "moveit_msgs/srv/ApplyPlanningScene",
}


def has_move_group(node: Node, namespace: str) -> bool:
    """Return whether a move_group serves `<namespace>/move_action` now."""
    return bool(node.context.graph.wait_for_action_server(
        in_namespace(namespace, "move_action"), 0.0))


class GoalRun:
    """One goal in flight: which action, and its handle once the server accepted it."""

    def __init__(self, action: str) -> None:
        self.action = action
        self.handle: Any = None
        self.cancel_asked = False
        self._lock = threading.Lock()

    def accepted(self, handle: Any) -> bool:
        """Keep the handle; return whether a cancel was asked before it came (send it now)."""
        with self._lock:
            self.handle = handle
            return self.cancel_asked

    def cancel(self) -> None:
        """Ask the server to cancel the goal (now, or as soon as it was accepted)."""
        with self._lock:
            self.cancel_asked = True
            handle = self.handle
        if handle is not None:
            handle.cancel_goal_async()


class MoveGroupLink:
    """The clients and subscriptions of one arm's move_group, made once and kept."""

    def __init__(self, node: Node, namespace: str) -> None:
        from ar4sim.graph.action import ActionClient

        self.node = node
        self.namespace = namespace
        self.store = node.context.store
        self.move_action = in_namespace(namespace, "move_action")
        self.execute_action = in_namespace(namespace, "execute_trajectory")
        self.move = ActionClient(node, MOVE_GROUP, self.move_action)
        self.execute = ActionClient(node, EXECUTE_TRAJECTORY, self.execute_action)
        self.clients = {name: node.create_client(srv, in_namespace(namespace, name))
                        for name, srv in SERVICES.items()}
        self._subscriptions: list[Any] = []

    def name(self, relative: str) -> str:
        """Return the full name of one of the move_group's interfaces."""
        return in_namespace(self.namespace, relative)

    # -- topics -------------------------------------------------------------------------------
    def listen(self, on_display: Callable[[Any], None], on_scene: Callable[[Any], None]) -> None:
        """Hear the planned paths and the monitored planning scene (executor thread)."""
        self._subscriptions.append(self.node.create_subscription(
            "moveit_msgs/msg/DisplayTrajectory", self.name("display_planned_path"),
            on_display, 10))
        # Volatile, as move_group publishes it: the panel asks get_planning_scene once anyway.
        self._subscriptions.append(self.node.create_subscription(
            "moveit_msgs/msg/PlanningScene", self.name("monitored_planning_scene"),
            on_scene, 10))

    def semantic(self, on_text: Callable[[str, str], None]) -> None:
        """Get the SRDF: `on_text(text, source)` from the topic, else move_group's parameter."""
        from ar4sim.graph.qos import qos_profile_latched

        topic = self.name(SEMANTIC_TOPIC)
        self._subscriptions.append(self.node.create_subscription(
            "std_msgs/msg/String", topic, lambda msg: on_text(str(msg.data), topic),
            qos_profile_latched))
        if self.node.context.graph.publishers(topic):
            return
        target = self.name("move_group")
        client = self.node.create_client("rcl_interfaces/srv/GetParameters",
                                         f"{target}/get_parameters")
        request = client.new_request(names=[SEMANTIC_PARAMETER])

        def answered(text: Any, error: str) -> None:
            if text is not None and len(text.values):
                on_text(str(text.values[0].string_value), f"{target} {SEMANTIC_PARAMETER}")
            else:
                on_text("", f"{target} {SEMANTIC_PARAMETER} ({error or 'not set'})")

        self._call(client, request, answered)

    # -- services -----------------------------------------------------------------------------
    def call(self, service: str, request: Any, done: Done) -> None:
        """Call one of SERVICES with `request`; `done(response | None, error)` later."""
        self._call(self.clients[service], request, done)

    def new_request(self, service: str) -> Any:
        """Return an empty request of one of SERVICES."""
        return self.clients[service].new_request()

    def _call(self, client: Any, request: Any, done: Done) -> None:
        call_service(self.node, client, request, done, "planning panel",
                     " (is the move_group running?)")

    def send(self, client: Any, goal: Any, run: GoalRun, done: Done) -> None:
        """Send `goal` on `client`'s action as `run`; `done(result | None, error)` when it ends.

        `done` is called exactly once, on this thread where the goal could not be sent.
        """
        done = guarded(self.node, done, "planning panel")

        def on_result(f: Any) -> None:
            error = f.exception()
            if error is not None or f.result() is None:
                done(None, f"{client.action_name}: no result ({error or 'no answer'})")
                return
            done(f.result().result, "")

        def on_handle(f: Any) -> None:
            error = f.exception()
            handle = None if error is not None else f.result()
            if error is not None:
                done(None, f"{client.action_name} did not take the goal: {error} (is the"
                     " move_group running?)")
                return
            if handle is None or not handle.accepted:
                done(None, f"{client.action_name} rejected the goal")
                return
            if run.accepted(handle):
                handle.cancel_goal_async()
            handle.get_result_async().add_done_callback(on_result)

        try:
            client.send_goal_async(goal).add_done_callback(on_handle)
        except Exception as exc:  # noqa: BLE001 - the panel says why; the viewer goes on
            done(None, f"{client.action_name}: {type(exc).__name__}: {exc}")

    def close(self) -> None:
        """Leave the graph: the clients and subscriptions go."""
        for subscription in self._subscriptions:
            self.node.destroy_subscription(subscription)
        for client in self.clients.values():
            self.node.destroy_client(client)
        self.move.destroy()
        self.execute.destroy()
