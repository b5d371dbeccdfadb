"""What the viewer hears from the graph: robots by namespace, their tf, joints and controllers.

A robot is found by its `<ns>/robot_description` topic; the viewer then listens to `<ns>/tf`,
`<ns>/tf_static` and `<ns>/joint_states`, and asks `<ns>/controller_manager/list_controllers`
now and then. Model poses come from every world's `/world/<name>/pose/info`.
"""

from __future__ import annotations

import re
import threading
from dataclasses import dataclass, field
from functools import partial
from typing import TYPE_CHECKING, Any

from ar4sim.viewer.tf_buffer import Matrix, TfBuffer, frame_key, transform_matrix

if TYPE_CHECKING:
    from ar4sim.graph import Node

DESCRIPTION_SUFFIX = "/robot_description"
POSE_TOPIC = re.compile(r"^/world/([^/]+)/pose/info$")
LIST_CONTROLLERS = "controller_manager/list_controllers"


def namespace_of(description_topic: str) -> str:
    """Return the namespace of a `<ns>/robot_description` topic ("" for the root one)."""
    return description_topic[: -len(DESCRIPTION_SUFFIX)]


def in_namespace(namespace: str, name: str) -> str:
    """Return `name` under `namespace` (`/left` + `tf` → `/left/tf`)."""
    return f"{namespace}/{name}"


@dataclass(frozen=True)
class ControllerRow:
    """One line of list_controllers: name, state, type and the command interfaces it claims."""

    name: str
    state: str
    type: str
    claimed: tuple[str, ...] = ()
    required: tuple[str, ...] = ()


@dataclass
class RobotFeed:
    """The latest of everything the graph said about the robot of `namespace`."""

    namespace: str
    tf: TfBuffer = field(default_factory=TfBuffer)
    description: str = ""
    description_version: int = 0
    joint_positions: dict[str, float] = field(default_factory=dict)
    controllers: tuple[ControllerRow, ...] = ()
    controllers_error: str = ""

    @property
    def label(self) -> str:
        """Return the name shown for this robot (`left` for `/left`, `robot` for the root)."""
        return self.namespace.strip("/") or "robot"


class GraphFeed:
    """Finds robots and worlds on the graph through `node` and keeps their latest state."""

    def __init__(self, node: Node) -> None:
        self.node = node
        self.store = node.context.store
        self._lock = threading.Lock()
        self._robots: dict[str, RobotFeed] = {}
        self._worlds: set[str] = set()
        self._model_poses: dict[str, Matrix] = {}
        self._clients: dict[str, Any] = {}
        self._pending: set[str] = set()

    # -- discovery ---------------------------------------------------------------------------
    def discover(self) -> list[str]:
        """Listen to robots and worlds that appeared since the last call; return new namespaces."""
        from ar4sim.graph.qos import QoSProfile, qos_profile_latched, qos_profile_sensor_data

        topics = self.node.context.graph.topics()
        new: list[str] = []
        for topic in topics:
            match = POSE_TOPIC.match(topic)
            if match and match.group(1) not in self._worlds:
                self._worlds.add(match.group(1))
                self.node.create_subscription(
                    "tf2_msgs/msg/TFMessage", topic, self._on_model_poses, 10
                )
            if not topic.endswith(DESCRIPTION_SUFFIX) or not self.node.context.graph.publishers(
                topic
            ):
                continue
            namespace = namespace_of(topic)
            if namespace in self._robots:
                continue
            robot = RobotFeed(namespace)
            with self._lock:
                self._robots[namespace] = robot
            new.append(namespace)
            node = self.node
            node.create_subscription("std_msgs/msg/String", topic,
                                     partial(self._on_description, robot),
                                     qos_profile_latched)
            node.create_subscription("tf2_msgs/msg/TFMessage", in_namespace(namespace, "tf"),
                                     robot.tf.add_message, 100)
            static = QoSProfile(depth=100, durability=qos_profile_latched.durability)
            node.create_subscription("tf2_msgs/msg/TFMessage",
                                     in_namespace(namespace, "tf_static"),
                                     robot.tf.add_message, static)
            node.create_subscription("sensor_msgs/msg/JointState",
                                     in_namespace(namespace, "joint_states"),
                                     partial(self._on_joint_states, robot),
                                     qos_profile_sensor_data)
        return new

    def robots(self) -> list[RobotFeed]:
        """Return the robots found so far, in the order they were found."""
        with self._lock:
            return list(self._robots.values())

    def robot(self, namespace: str) -> RobotFeed | None:
        """Return the robot of `namespace`, or None."""
        with self._lock:
            return self._robots.get(namespace)

    def model_poses(self) -> dict[str, Matrix]:
        """Return every world model's pose in the world frame, by model name."""
        with self._lock:
            return dict(self._model_poses)

    # -- callbacks (executor thread) -------------------------------------------------------
    def _on_description(self, robot: RobotFeed, msg: Any) -> None:
        if msg.data and msg.data != robot.description:
            robot.description = msg.data
            robot.description_version += 1

    def _on_joint_states(self, robot: RobotFeed, msg: Any) -> None:
        positions = dict(robot.joint_positions)
        for name, value in zip(msg.name, msg.position, strict=False):
            positions[name] = float(value)
        robot.joint_positions = positions

    def _on_model_poses(self, msg: Any) -> None:
        poses = {frame_key(t.child_frame_id): transform_matrix(t.transform)
                 for t in msg.transforms}
        with self._lock:
            self._model_poses.update(poses)

    # -- controllers -----------------------------------------------------------------------------
    def refresh_controllers(self, timeout_s: float = 2.0) -> None:
        """Ask each robot's controller manager for its controllers (answers arrive later)."""
        for robot in self.robots():
            name = in_namespace(robot.namespace, LIST_CONTROLLERS)
            client = self._clients.get(name)
            if client is None:
                client = self.node.create_client("controller_manager_msgs/srv/ListControllers",
                                                 name)
                self._clients[name] = client
            if name in self._pending:
                continue
            if not client.service_is_ready():
                robot.controllers_error = f"no controller manager answers {name}"
                continue
            self._pending.add(name)
            future = client.call_async(client.new_request(), timeout_s=timeout_s)
            future.add_done_callback(partial(self._on_controllers, robot, name))

    def _on_controllers(self, robot: RobotFeed, name: str, future: Any) -> None:
        self._pending.discard(name)
        error = future.exception()
        if error is not None:
            robot.controllers_error = str(error)
            return
        response = future.result()
        robot.controllers = tuple(
            ControllerRow(c.name, c.state, c.type, tuple(c.claimed_interfaces),
                          tuple(c.required_command_interfaces))
            for c in response.controller
        )
        robot.controllers_error = ""


def model_for(namespace: str, model_names: list[str]) -> str | None:
    """Return the world model that holds the robot of `namespace`, or None.

    The seed's launch file spawns the robot of `/left` as model `/left_arm`; a model named like
    the namespace, or like it followed by `_`, is taken.
    """
    key = namespace.strip("/")
    if not key:
        return None
    exact = [m for m in model_names if m.strip("/") == key]
    if exact:
        return exact[0]
    prefixed = sorted(m for m in model_names if m.strip("/").startswith(key + "_"))
    return prefixed[0] if prefixed else None

