"""moveit_servo's `servo_node`: real-time jogging of one arm from twist, joint or pose commands.

Run per arm namespace (`__ns:=/left`); relative topic names resolve there. It reads
`moveit_servo.*` as moveit.launch.py hands them (ParameterBuilder's dict under the
`moveit_servo` key), robot_description, robot_description_semantic,
robot_description_kinematics.* and, where given, robot_description_planning.joint_limits.*.

Subscribes `cartesian_command_in_topic` (geometry_msgs/TwistStamped), `joint_command_in_topic`
(control_msgs/JointJog), `pose_command_in_topic` (geometry_msgs/PoseStamped) and `joint_topic`;
publishes `status_topic` (moveit_msgs/ServoStatus) and `command_out_topic`
(trajectory_msgs/JointTrajectory or std_msgs/Float64MultiArray); serves `~/switch_command_type`
(moveit_msgs/srv/ServoCommandType) and `~/pause_servo` (std_srvs/srv/SetBool). The loop runs
every `publish_period` of wall time, as upstream's; stamps use the node clock (sim time with
`use_sim_time`).
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ar4sim.nodes.moveit_servo.conversions import (
    joint_jog_command,
    multi_array_msg,
    pose_command,
    status_msg,
    trajectory_msg,
    twist_command,
)
from ar4sim.servo.commands import Command
from ar4sim.servo.errors import ServoConfigError
from ar4sim.servo.loop import TRAJECTORY_OUT, CycleOutput, ServoLoop
from ar4sim.servo.parameters import read_parameters
from ar4sim.servo.robot import ServoRobot

if TYPE_CHECKING:
    from ar4sim.description.srdf import SemanticModel
    from ar4sim.description.urdf import UrdfModel
    from ar4sim.graph import Context
    from ar4sim.nodes.moveit_ros_move_group.world_feed import WorldFeed, WorldView
    from ar4sim.nodes.registry import RunContext
    from ar4sim.planning.scene import PlanningScene

NODE_NAME = "servo_node"
ROBOT_DESCRIPTION = "robot_description"
ROBOT_DESCRIPTION_SEMANTIC = "robot_description_semantic"
KINEMATICS = "robot_description_kinematics"
JOINT_LIMITS = "robot_description_planning.joint_limits"
# moveit_servo waits this long for a complete state of the group, then gives up.
STATE_WAIT_S = 5.0
STATE_LOG_EVERY_S = 1.0

TWIST = "geometry_msgs/msg/TwistStamped"
JOINT_JOG = "control_msgs/msg/JointJog"
POSE = "geometry_msgs/msg/PoseStamped"
JOINT_STATE = "sensor_msgs/msg/JointState"
SERVO_STATUS = "moveit_msgs/msg/ServoStatus"
COMMAND_TYPE_SRV = "moveit_msgs/srv/ServoCommandType"
SET_BOOL_SRV = "std_srvs/srv/SetBool"
OUT_TYPES = {TRAJECTORY_OUT: "trajectory_msgs/msg/JointTrajectory",
             "std_msgs/Float64MultiArray": "std_msgs/msg/Float64MultiArray"}


class ServoNodeError(Exception):
    """servo_node cannot start: its parameters, descriptions or joint states are unusable."""


def joint_limits(flat: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """Return joint → {has_velocity_limits, max_velocity, …} from flattened parameters."""
    from ar4sim.parameter_tree import ParameterTreeError, unflatten

    try:
        tree = unflatten(flat, JOINT_LIMITS)
    except ParameterTreeError as exc:
        raise ServoConfigError(str(exc)) from exc
    return {joint: keys for joint, keys in tree.items() if isinstance(keys, dict)}


def descriptions(flat: Mapping[str, Any]) -> tuple[UrdfModel, SemanticModel]:
    """Return the arm's URDF and SRDF from the description parameters among `flat`."""
    from ar4sim.description.errors import DescriptionError
    from ar4sim.description.srdf import parse_srdf
    from ar4sim.description.urdf import parse_urdf

    texts = []
    for name in (ROBOT_DESCRIPTION, ROBOT_DESCRIPTION_SEMANTIC):
        value = flat.get(name, "")
        if not isinstance(value, str) or not value.strip():
            raise ServoConfigError(f"parameter {name!r} is missing or empty; give the expanded "
                                   "xacro text (moveit.launch.py passes it)")
        texts.append(value)
    try:
        urdf = parse_urdf(texts[0], f"<{ROBOT_DESCRIPTION}>")
        srdf = parse_srdf(texts[1], f"<{ROBOT_DESCRIPTION_SEMANTIC}>")
    except DescriptionError as exc:
        raise ServoConfigError(str(exc)) from exc
    return urdf, srdf


class ServoNode:
    """servo_node of one arm on the graph."""

    def __init__(self, context: Context, cli_args: list[str] | None = None) -> None:
        from ar4sim.graph import MultiThreadedExecutor, Node, ReentrantCallbackGroup

        node = Node(context, NODE_NAME, cli_args=cli_args, allow_undeclared_parameters=True,
                    automatically_declare_parameters_from_overrides=True)
        self.node = node
        self.log = node.get_logger()
        self.store = context.store
        self.scene: PlanningScene | None = None
        self.urdf: UrdfModel | None = None
        self.scene_lock = threading.Lock()
        try:
            flat = {n: node.get_parameter(n).value for n in node.parameter_store.names()}
            self.params = read_parameters(flat)
            urdf, srdf = descriptions(flat)
            self.robot = ServoRobot(urdf, srdf, self.params.move_group_name, joint_limits(flat))
            loop = self._build_loop(urdf, srdf, flat)
        except ServoConfigError as exc:
            node.destroy_node()
            raise ServoNodeError(str(exc)) from exc
        except BaseException:
            node.destroy_node()
            raise
        self.loop = loop
        # With collision checking, the other arms and the world's models are obstacles too,
        # followed as move_group follows them, at the collision check rate.
        self.world: WorldFeed | None = None
        if self.scene is not None:
            from ar4sim.nodes.moveit_ros_move_group.world_feed import (
                SceneWorld,
                WorldFeed,
                own_model_name,
            )

            scene_world = SceneWorld(self.scene, self.urdf, self.log)

            def on_world(view: WorldView) -> None:
                with self.scene_lock:
                    scene_world.take(view)

            self.world = WorldFeed(node, own_model_name(node.get_namespace()),
                                   self.scene.group_joints, on_world,
                                   period_s=1.0 / self.params.collision_check_rate)
        for name in self.params.unknown:
            self.log.warning(f"parameter moveit_servo.{name} is not a servo parameter; ignored")
        if not any(k.startswith(f"{KINEMATICS}.{self.params.move_group_name}.") for k in flat):
            self.log.warning(f"no kinematics solver configured for group "
                             f"'{self.params.move_group_name}' ({KINEMATICS}); servo uses the "
                             "group's Jacobian, as it always does here")
        self._positions: dict[str, float] = {}
        self._state_seen = threading.Event()
        group = ReentrantCallbackGroup()
        p = self.params
        node.create_subscription(JOINT_STATE, p.joint_topic, self._on_joint_state, 10,
                                 callback_group=group)
        for kind, topic, convert in ((TWIST, p.cartesian_command_in_topic, twist_command),
                                     (JOINT_JOG, p.joint_command_in_topic, joint_jog_command),
                                     (POSE, p.pose_command_in_topic, pose_command)):
            node.create_subscription(kind, topic, self._receiver(convert), 10,
                                     callback_group=group)
        self.status_pub = node.create_publisher(SERVO_STATUS, p.status_topic, 10)
        self.out_pub = node.create_publisher(OUT_TYPES[p.command_out_type],
                                             p.command_out_topic, 10)
        node.create_service(COMMAND_TYPE_SRV, "~/switch_command_type", self._srv_switch,
                            callback_group=group)
        node.create_service(SET_BOOL_SRV, "~/pause_servo", self._srv_pause,
                            callback_group=group)
        self.executor = MultiThreadedExecutor(num_threads=4)
        self.executor.add_node(node)
        self.cycle_times_s: list[float] = []

    def _build_loop(self, urdf: UrdfModel, srdf: SemanticModel,
                    flat: Mapping[str, Any]) -> ServoLoop:
        from ar4sim.servo.collision import CollisionScale
        from ar4sim.servo.servo import Servo

        collision = None
        p = self.params
        if p.check_collisions:
            from ar4sim.planning.errors import PlanningError
            from ar4sim.planning.scene import PlanningScene

            try:
                scene = PlanningScene(urdf, srdf, p.move_group_name,
                                      joint_limits=joint_limits(flat))
            except PlanningError as exc:
                raise ServoConfigError(f"collision checking: {exc}") from exc
            self.scene, self.urdf = scene, urdf

            def is_valid(positions: Sequence[float]) -> Any:
                with self.scene_lock:  # the world feed moves the other arms meanwhile
                    return scene.is_state_valid(positions)

            collision = CollisionScale(is_valid, self.robot,
                                       p.self_collision_proximity_threshold,
                                       p.scene_collision_proximity_threshold,
                                       p.collision_check_rate)
        return ServoLoop(Servo(p, self.robot, collision, warn=self.log.warning))

    # -- callbacks ------------------------------------------------------------------------------

    def _on_joint_state(self, msg: Any) -> None:
        names = [str(n) for n in msg.name]
        positions = [float(v) for v in msg.position]
        if len(names) != len(positions):
            self.log.warning(f"{self.params.joint_topic}: {len(names)} names but "
                             f"{len(positions)} positions; ignored")
            return
        self._positions = {**self._positions, **dict(zip(names, positions, strict=True))}
        if all(j in self._positions for j in self.robot.joint_names):
            self._state_seen.set()

    def _receiver(self, convert: Callable[[Any, float], Command]) -> Callable[[Any], None]:
        def receive(msg: Any) -> None:
            self.loop.receive(convert(msg, self.node.get_clock().now_ns() / 1e9))

        return receive

    def measured(self) -> np.ndarray:
        """Return the group's last measured positions (group order)."""
        positions = self._positions
        return np.array([positions[j] for j in self.robot.joint_names])

    def _srv_switch(self, request: Any, response: Any) -> Any:
        response.success = self.loop.switch_command_type(int(request.command_type))
        return response

    def _srv_pause(self, request: Any, response: Any) -> Any:
        if not self._state_seen.is_set():
            response.success = False
            response.message = f"no joint state of the group yet on {self.params.joint_topic}"
            return response
        response.message = self.loop.set_paused(bool(request.data), self.measured())
        response.success = True
        self.log.info(response.message)
        return response

    # -- the loop -------------------------------------------------------------------------------

    def wait_for_state(self, stop: threading.Event) -> bool:
        """Wait for a complete joint state of the group; False after STATE_WAIT_S without one."""
        deadline = time.monotonic() + STATE_WAIT_S
        while not self._state_seen.wait(STATE_LOG_EVERY_S):
            if stop.is_set():
                return False
            if time.monotonic() >= deadline:
                return False
            self.log.info(f"waiting for a complete joint state of group "
                          f"'{self.params.move_group_name}' on {self.params.joint_topic}")
        return True

    def run(self, stop: threading.Event) -> None:
        """Run a cycle every publish_period of wall time until `stop` is set."""
        period = self.params.publish_period
        next_tick = time.monotonic()
        while not stop.is_set():
            started = time.perf_counter()
            out = self.loop.cycle(self.measured(), self.node.get_clock().now_ns() / 1e9)
            self._publish(out)
            self.cycle_times_s.append(time.perf_counter() - started)
            del self.cycle_times_s[:-1000]
            next_tick += period
            delay = next_tick - time.monotonic()
            if delay < -period:  # fell behind (a slow machine): do not try to catch up
                next_tick = time.monotonic()
            stop.wait(max(0.0, delay))

    def _publish(self, out: CycleOutput) -> None:
        if out.status is None:
            return  # paused: nothing, not even a status
        p = self.params
        if out.trajectory is not None:
            self.out_pub.publish(trajectory_msg(
                self.store, self.robot.joint_names, out.trajectory,
                (p.publish_joint_positions, p.publish_joint_velocities,
                 p.publish_joint_accelerations)))
        elif out.state is not None and not self.loop.trajectory_out:
            self.out_pub.publish(multi_array_msg(self.store, out.state,
                                                 p.publish_joint_positions))
        self.status_pub.publish(status_msg(self.store, out.status))

    def close(self) -> None:
        """Leave the graph."""
        if self.world is not None:
            self.world.stop()
        self.executor.shutdown()
        self.node.destroy_node()


def main(run: RunContext) -> int:
    """Run servo_node until shutdown; return 1 when it cannot start."""
    from ar4sim.graph import GraphError

    try:
        servo = ServoNode(run.graph, cli_args=run.argv)
    except (ServoNodeError, GraphError) as exc:
        logging.getLogger("ar4sim.servo_node").error(str(exc))
        return 1
    spin = threading.Thread(target=servo.executor.spin, name="servo_node executor", daemon=True)
    spin.start()
    try:
        if not servo.wait_for_state(run.shutdown):
            if not run.shutdown.is_set():
                servo.log.error(
                    f"no complete joint state of group '{servo.params.move_group_name}' on "
                    f"{servo.params.joint_topic} within {STATE_WAIT_S:g} s; exiting")
                return 1
            return 0
        servo.log.info(f"Servo initialized successfully for group "
                       f"'{servo.params.move_group_name}'; commands in "
                       f"{servo.robot.planning_frame}, output on {servo.params.command_out_topic}")
        run.ready.set()
        if servo.world is not None:
            servo.world.start()
        servo.run(run.shutdown)
    finally:
        servo.close()
    return 0
