"""`annin_ar4_joystick_servo joystick_servo.py`: a gamepad drives an arm through servo_node.

Reads `/joy` (joy_node's Xbox order) every `period` and acts on the arm that is live, as the AR4
examples' node does (rules in `ar4sim.teleop.joystick`): twists to
`<arm>/servo_node/delta_twist_cmds` stamped now in `frame_id`, pause and resume through
`<arm>/servo_node/pause_servo`, the gripper through `<arm>/gripper_controller/gripper_cmd`, and
the reset move through `<arm>/move_action` (move_group). Each servo is switched to TWIST
commands when it first answers. With several `arms` (namespaces such as "left", "right"), Back
makes the next arm live; `~/live_arm` (std_msgs/String, latched) says which one is.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.teleop.joystick import (
    JoystickTeleop,
    MoveGripper,
    Pause,
    Reset,
    SendTwist,
    SwitchArm,
)
from ar4sim.teleop.xbox import ANGULAR_SCALE, LINEAR_SCALE, ZERO_TWIST, JoyLayoutError, Twist

if TYPE_CHECKING:
    from ar4sim.graph import Node
    from ar4sim.nodes.registry import RunContext

NODE_NAME = "joystick_servo"
JOY = "sensor_msgs/msg/Joy"
TWIST = "geometry_msgs/msg/TwistStamped"
STRING = "std_msgs/msg/String"
SET_BOOL = "std_srvs/srv/SetBool"
SERVO_COMMAND_TYPE = "moveit_msgs/srv/ServoCommandType"
GRIPPER_COMMAND = "control_msgs/action/GripperCommand"
MOVE_GROUP = "moveit_msgs/action/MoveGroup"
TWIST_COMMAND_TYPE = 1  # ServoCommandType.Request.TWIST
MOVEIT_SUCCESS = 1
WAIT_LOG_EVERY_S = 2.0
LAYOUT_LOG_EVERY_S = 5.0


def arm_prefix(arm: str) -> str:
    """Return the namespace prefix of `arm` ('' for the root namespace, else '/<arm>')."""
    arm = arm.strip("/")
    return f"/{arm}" if arm else ""


class ArmLink:
    """The topics, services and actions of one arm, and whether its servo takes twists yet."""

    def __init__(self, node: Node, arm: str) -> None:
        from ar4sim.graph.action import ActionClient

        self.arm = arm
        prefix = arm_prefix(arm)
        self.twist = node.create_publisher(TWIST, f"{prefix}/servo_node/delta_twist_cmds", 10)
        self.pause = node.create_client(SET_BOOL, f"{prefix}/servo_node/pause_servo")
        self.command_type = node.create_client(
            SERVO_COMMAND_TYPE, f"{prefix}/servo_node/switch_command_type")
        self.gripper = ActionClient(node, GRIPPER_COMMAND,
                                    f"{prefix}/gripper_controller/gripper_cmd")
        self.move = ActionClient(node, MOVE_GROUP, f"{prefix}/move_action")
        self.ready = False  # servo switched to TWIST
        self.switching = False


class JoystickServo:
    """The node: the teleop state of `ar4sim.teleop`, connected to each arm's servo and gripper."""

    def __init__(self, node: Node) -> None:
        self.node = node
        self.log = node.get_logger()
        store = node.context.store
        self.store = store
        arms = [str(a) for a in node.declare_parameter("arms", [""]).value]
        self.period_s = float(node.declare_parameter("period", 0.05).value)
        self.frame_id = str(node.declare_parameter("frame_id", "base_link").value)
        self.group = str(node.declare_parameter("move_group_name", "ar_manipulator").value)
        self.end_effector = str(node.declare_parameter("end_effector", "link_6").value)
        self.planner_id = str(
            node.declare_parameter("planner_id", "RRTConnectkConfigDefault").value)
        self.reset_position = [float(v) for v in node.declare_parameter(
            "reset_position", [0.0, -0.35, 0.30]).value]
        self.reset_orientation = [float(v) for v in node.declare_parameter(
            "reset_orientation", [0.0, 1.0, 0.0, 0.0]).value]
        self.gripper_open = float(node.declare_parameter("gripper_open_position", 0.014).value)
        linear = float(node.declare_parameter("linear_scale", LINEAR_SCALE).value)
        angular = float(node.declare_parameter("angular_scale", ANGULAR_SCALE).value)
        joy_topic = str(node.declare_parameter("joy_topic", "/joy").value)
        # joy_node repeats the pad's state 20 times a second; a /joy older than this means the
        # pad or joy_node is gone, and its last stick position must not drive the arm on.
        self.joy_timeout_s = float(node.declare_parameter("joy_timeout", 0.5).value)
        self._check(arms)
        self.teleop = JoystickTeleop(arms, linear, angular)
        self.links = {arm: ArmLink(node, arm) for arm in arms}
        self._lock = threading.Lock()
        self._joy: Any = None
        self._joy_at = 0.0  # time.monotonic() of its arrival
        self._joy_stale = False
        self._logged: dict[str, float] = {}
        from ar4sim.graph import DurabilityPolicy, QoSProfile

        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.live_pub = node.create_publisher(STRING, "~/live_arm", latched)
        node.create_subscription(JOY, joy_topic, self._on_joy, 10)
        node.create_timer(self.period_s, self._tick)
        self._publish_live()

    def _check(self, arms: list[str]) -> None:
        if not arms:
            raise ValueError("parameter 'arms' is empty; give one namespace per arm ('' = root)")
        if not self.joy_timeout_s > 0.0:
            raise ValueError(f"parameter 'joy_timeout' is {self.joy_timeout_s!r} s; valid: > 0")
        if not 0.0 < self.period_s <= 1.0:
            raise ValueError(f"parameter 'period' is {self.period_s!r} s; valid: (0, 1]")
        if len(self.reset_position) != 3 or len(self.reset_orientation) != 4:
            raise ValueError("parameters 'reset_position' (x y z) and 'reset_orientation' "
                             "(x y z w) need 3 and 4 numbers")

    # -- input -----------------------------------------------------------------------------

    def _on_joy(self, msg: Any) -> None:
        self._joy, self._joy_at = msg, time.monotonic()

    def _throttled(self, key: str, every_s: float, text: str, error: bool = False) -> None:
        now = time.monotonic()
        if now - self._logged.get(key, -1e9) >= every_s:
            self._logged[key] = now
            (self.log.error if error else self.log.info)(text)

    def _tick(self) -> None:
        for link in self.links.values():
            if not link.ready:
                self._prepare(link)
        msg = self._joy
        if msg is None:
            return
        if time.monotonic() - self._joy_at > self.joy_timeout_s:
            if not self._joy_stale:
                self._joy_stale = True
                self.log.warning(f"no /joy for {self.joy_timeout_s:g} s: sending nothing, so "
                                 "servo stops the arm")
            return
        self._joy_stale = False
        with self._lock:
            try:
                commands = self.teleop.tick(list(msg.axes), list(msg.buttons))
            except JoyLayoutError as exc:
                # Nothing goes to the arm: its servo times out and holds it.
                self._throttled("layout", LAYOUT_LOG_EVERY_S, f"ignoring /joy: {exc}", True)
                return
        for command in commands:
            self._run(command)

    def _prepare(self, link: ArmLink) -> None:
        """Switch the arm's servo to TWIST once its service is there."""
        if link.switching:
            return
        if not link.command_type.service_is_ready():
            self._throttled(f"wait {link.arm}", WAIT_LOG_EVERY_S,
                            f"waiting for {link.command_type.service_name}")
            return
        link.switching = True

        def switched(future: Any) -> None:
            link.switching = False
            error = future.exception()
            if error is None and future.result().success:
                link.ready = True
                self.log.info(f"servo of arm '{link.arm or '/'}' takes twists")
            else:
                self.log.error(f"{link.command_type.service_name} failed: "
                               f"{error or 'success false'}")

        link.command_type.call_async(
            link.command_type.new_request(command_type=TWIST_COMMAND_TYPE)
        ).add_done_callback(switched)

    # -- output ----------------------------------------------------------------------------

    def _run(self, command: Any) -> None:
        if isinstance(command, SendTwist):
            link = self.links[command.arm]
            if link.ready:
                self._send_twist(link, command.twist)
        elif isinstance(command, Pause):
            self._pause(self.links[command.arm], command.paused, lambda _ok: None)
        elif isinstance(command, MoveGripper):
            self._move_gripper(self.links[command.arm], command.position, lambda _ok: None)
        elif isinstance(command, Reset):
            self._reset(self.links[command.arm])
        elif isinstance(command, SwitchArm):
            self._send_twist(self.links[command.previous], ZERO_TWIST)
            self.log.info(f"the pad drives arm '{command.arm}' now")
            self._publish_live()

    def _publish_live(self) -> None:
        self.live_pub.publish(self.store.new(STRING, data=self.teleop.live_arm))

    def _send_twist(self, link: ArmLink, twist: Twist) -> None:
        msg = self.store.new(TWIST)
        msg.header.stamp = self.node.now().to_msg()
        msg.header.frame_id = self.frame_id
        msg.twist.linear.x, msg.twist.linear.y, msg.twist.linear.z = twist.linear
        msg.twist.angular.x, msg.twist.angular.y, msg.twist.angular.z = twist.angular
        link.twist.publish(msg)

    def _pause(self, link: ArmLink, paused: bool, then: Callable[[bool], None]) -> None:
        what = "pausing" if paused else "resuming"
        self.log.info(f"{what} servo of arm '{link.arm or '/'}'")

        def answered(future: Any) -> None:
            error = future.exception()
            ok = error is None and bool(future.result().success)
            if not ok:
                self.log.error(f"{what} servo failed: {error or 'success false'}")
            then(ok)

        link.pause.call_async(link.pause.new_request(data=paused)).add_done_callback(answered)

    def _send_goal(self, client: Any, goal: Any, what: str,
                   then: Callable[[Any], None]) -> None:
        """Send `goal`; `then(result)` with its result, or None when it failed."""
        def on_result(future: Any) -> None:
            error = future.exception()
            if error is not None:
                self.log.error(f"{what}: {error}")
                then(None)
                return
            then(future.result().result)

        def on_handle(future: Any) -> None:
            error = future.exception()
            if error is not None or not future.result().accepted:
                self.log.error(f"{what}: goal {'rejected' if error is None else error}")
                then(None)
                return
            future.result().get_result_async().add_done_callback(on_result)

        if not client.server_is_ready():
            self.log.error(f"{what}: no action server on {client.action_name}")
            then(None)
            return
        client.send_goal_async(goal).add_done_callback(on_handle)

    def _move_gripper(self, link: ArmLink, position: float,
                      then: Callable[[bool], None]) -> None:
        goal = self.store.new(f"{GRIPPER_COMMAND}_Goal")
        goal.command.position = float(position)

        def done(result: Any) -> None:
            if result is not None and result.stalled:
                self.log.error("gripper command stalled")
            then(result is not None)

        self._send_goal(link.gripper, goal, f"gripper of arm '{link.arm or '/'}'", done)

    def reset_goal(self) -> Any:
        """Return the MoveGroup goal moving the end effector to the reset pose (plan and run)."""
        from ar4sim.msgs.yaml import fill_message
        from ar4sim.planning.goal_messages import pose_constraints

        return fill_message(self.store, f"{MOVE_GROUP}_Goal", {
            "request": {
                "group_name": self.group,
                "start_state": {"is_diff": True},
                "goal_constraints": [pose_constraints(
                    [*self.reset_position, *self.reset_orientation], self.end_effector,
                    self.frame_id)],
                "planner_id": self.planner_id,
                "num_planning_attempts": 5,
                "allowed_planning_time": 5.0,
                "max_velocity_scaling_factor": 1.0,
                "max_acceleration_scaling_factor": 1.0,
            },
            "planning_options": {"plan_only": False, "planning_scene_diff": {
                "is_diff": True, "robot_state": {"is_diff": True}}},
        })

    def _reset(self, link: ArmLink) -> None:
        """Pause servo, move to the reset pose, open the gripper, resume (each after the last)."""
        name = link.arm or "/"

        def finish(_ok: bool) -> None:
            with self._lock:
                self.teleop.reset_done(link.arm)
            self.log.info(f"arm '{name}' reset; servo runs again")

        def resume(_ok: bool) -> None:
            self._pause(link, False, finish)

        def moved(result: Any) -> None:
            code = None if result is None else int(result.error_code.val)
            if code != MOVEIT_SUCCESS:
                self.log.error(f"reset move of arm '{name}' failed (MoveItErrorCodes {code})")
            self._move_gripper(link, self.gripper_open, resume)

        def paused(ok: bool) -> None:
            if not ok:
                finish(False)
                return
            self.log.info(f"resetting arm '{name}'")
            self._send_goal(link.move, self.reset_goal(), f"reset move of arm '{name}'", moved)

        self._pause(link, True, paused)


def main(run: RunContext) -> int:
    """Run the node until shutdown; return 1 when its parameters are wrong."""
    from ar4sim.graph import Node
    from ar4sim.nodes.demo_nodes.spin import spin_until_shutdown

    node = Node(run.graph, NODE_NAME, cli_args=run.argv)
    try:
        JoystickServo(node)
    except ValueError as exc:
        node.get_logger().error(str(exc))
        node.destroy_node()
        return 1
    node.get_logger().info("Joystick Servo Node has been started.")
    return spin_until_shutdown(node, run)
