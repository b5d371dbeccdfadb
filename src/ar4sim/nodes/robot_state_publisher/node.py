"""The `robot_state_publisher` node: tf of a URDF robot from its joint states.

Parameters: `robot_description` (URDF text, required), `publish_frequency` (Hz, [0, 1000],
default 20; a rate limit by joint-state stamps), `ignore_timestamp` (false), `frame_prefix`
(""), `use_sim_time`. Subscribes `joint_states` (sensor-data QoS); publishes `/tf` on each
accepted joint state (one transform per moving joint present, stamped with the joint state's
stamp), `/tf_static` once per description (transient local, every fixed joint in one message)
and `robot_description` (transient local). A new `robot_description` is parsed, then
republished with its static transforms; one that does not parse is refused. As upstream still
allows, a URDF file named as the first argument stands in for an empty robot_description.
"""

from __future__ import annotations

import threading
from typing import TYPE_CHECKING, Any

from ar4sim.nodes.robot_state_publisher.transforms import (
    JointTransforms,
    PublishRateLimit,
    Transform,
)

if TYPE_CHECKING:
    from ar4sim.graph import Context
    from ar4sim.nodes.registry import RunContext

NODE_NAME = "robot_state_publisher"


class RobotStatePublisherError(Exception):
    """The node cannot start: no or a bad robot_description, a bad publish_frequency."""


class RobotStatePublisher:
    """robot_state_publisher on the graph."""

    def __init__(self, context: Context, cli_args: list[str] | None = None) -> None:
        from ar4sim.graph import Node, Parameter
        from ar4sim.graph.qos import qos_profile_latched, qos_profile_sensor_data
        from ar4sim.msgs import default_store

        self.store = default_store()
        node = Node(context, NODE_NAME, cli_args=cli_args)
        self.node = node
        self.logger = node.get_logger()
        try:
            description = node.declare_parameter("robot_description", "").value
            frequency = node.declare_parameter("publish_frequency", 20.0).value
            ignore = node.declare_parameter("ignore_timestamp", False).value
            prefix = node.declare_parameter("frame_prefix", "").value
            if not isinstance(frequency, (int, float)) or not 0.0 <= float(frequency) <= 1000.0:
                raise RobotStatePublisherError(
                    f"publish_frequency must be within [0, 1000] Hz, got {frequency!r}"
                )
            if not description:
                description = _description_from_file_argument(cli_args or [])
                node.set_parameters([Parameter("robot_description", description)])
            self.frame_prefix = str(prefix)
            self.limit = PublishRateLimit(float(frequency), bool(ignore))
            self.transforms = self._parse(str(description))
        except Exception:
            # A node that cannot start leaves nothing on the graph.
            node.destroy_node()
            raise
        self.tf_pub = node.create_publisher("tf2_msgs/msg/TFMessage", "/tf", 100)
        self.static_pub = node.create_publisher(
            "tf2_msgs/msg/TFMessage", "/tf_static", qos_profile_latched
        )
        self.description_pub = node.create_publisher(
            "std_msgs/msg/String", "robot_description", qos_profile_latched
        )
        node.add_on_set_parameters_callback(self._on_parameters)
        # Joint states are turned into /tf in the thread that delivers them (in the dual-arm
        # launch, the world's, right after the controller cycle that made them): a hand-over
        # to an executor thread per message would cost more than the work itself.
        self._joint_states_lock = threading.Lock()
        node.create_subscription(
            "sensor_msgs/msg/JointState", "joint_states", self._on_joint_states,
            qos_profile_sensor_data, direct=True,
        )
        self.description = str(description)
        self._publish_description()

    def _parse(self, urdf: str) -> JointTransforms:
        from ar4sim.description.errors import DescriptionError
        from ar4sim.description.urdf import parse_urdf

        try:
            return JointTransforms(parse_urdf(urdf, "<robot_description>"), self.frame_prefix)
        except DescriptionError as exc:
            raise RobotStatePublisherError(f"robot_description does not parse: {exc}") from exc

    def _publish_description(self) -> None:
        self.description_pub.publish(self.store.new("std_msgs/msg/String", data=self.description))
        stamp = self.node.get_clock().now().to_msg()
        self.static_pub.publish(self._tf_message(self.transforms.static_transforms(), stamp))

    def _tf_message(self, transforms: list[Transform], stamp: Any) -> Any:
        return tf_message(self.store, transforms, stamp)

    def _on_joint_states(self, msg: Any) -> None:
        with self._joint_states_lock:  # messages of other processes come on another thread
            self._take_joint_states(msg)

    def _take_joint_states(self, msg: Any) -> None:
        names = list(msg.name)
        # Python floats, not numpy scalars: the transforms' arithmetic is quicker on them.
        position = msg.position
        positions = position.tolist() if hasattr(position, "tolist") else list(position)
        if len(positions) != len(names):
            if not positions:
                self.logger.warning("joint_states without positions ignored")
            return
        stamp_ns = int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec)
        if not self.limit.accept(names, stamp_ns):
            return
        moving = self.transforms.moving_transforms(dict(zip(names, positions, strict=True)))
        if moving:
            self.tf_pub.publish(self._tf_message(moving, msg.header.stamp))

    def _on_parameters(self, parameters: list[Any]) -> Any:
        from ar4sim.graph.parameters import SetResult

        for parameter in parameters:
            if parameter.name != "robot_description":
                continue
            text = parameter.value
            if not isinstance(text, str) or not text:
                return SetResult(False, "robot_description must be non-empty URDF text")
            try:
                self.transforms = self._parse(text)
            except RobotStatePublisherError as exc:
                return SetResult(False, str(exc))
            self.description = text
            self._publish_description()
        return SetResult(True)


def tf_message(store: Any, transforms: list[Transform], stamp: Any) -> Any:
    """Return the tf2_msgs/TFMessage of `transforms`, every one stamped `stamp`."""
    out = []
    for t in transforms:
        out.append(store.new(
            "geometry_msgs/msg/TransformStamped",
            header=store.new("std_msgs/msg/Header", stamp=stamp, frame_id=t.parent),
            child_frame_id=t.child,
            transform=store.new(
                "geometry_msgs/msg/Transform",
                translation=store.new("geometry_msgs/msg/Vector3", x=t.translation[0],
                                      y=t.translation[1], z=t.translation[2]),
                rotation=store.new("geometry_msgs/msg/Quaternion", x=t.rotation[0],
                                   y=t.rotation[1], z=t.rotation[2], w=t.rotation[3]),
            ),
        ))
    return store.new("tf2_msgs/msg/TFMessage", transforms=out)


def _description_from_file_argument(argv: list[str]) -> str:
    """Return the URDF of the file named by the first argument (the deprecated way to give it)."""
    own = argv[: argv.index("--ros-args")] if "--ros-args" in argv else list(argv)
    if not own:
        raise RobotStatePublisherError(
            "robot_description is empty; give the URDF text as parameter robot_description"
        )
    try:
        with open(own[0], encoding="utf-8") as file:
            return file.read()
    except OSError as exc:
        raise RobotStatePublisherError(
            f"robot_description is empty and the URDF file '{own[0]}' cannot be read: "
            f"{exc.strerror}"
        ) from exc


def main(run: RunContext) -> int:
    """Run robot_state_publisher until shutdown; return 1 when it cannot start."""
    from ar4sim.graph import GraphError, SingleThreadedExecutor

    try:
        rsp = RobotStatePublisher(run.graph, cli_args=run.argv)
    except (RobotStatePublisherError, GraphError) as exc:
        import logging

        logging.getLogger("ar4sim.robot_state_publisher").error(str(exc))
        return 1
    executor = SingleThreadedExecutor()
    executor.add_node(rsp.node)
    try:
        while not run.shutdown.is_set():
            executor.spin_once(timeout_s=0.1)
    finally:
        executor.shutdown()
        destroy = getattr(rsp.node, "destroy_node", None)
        if destroy is not None:
            destroy()
    return 0
