"""Gamepad teleoperation of either arm, as a user runs it: the multi-arm gazebo.launch.py, then
moveit.launch.py, then joystick_servo.launch.py; this process plays the pad, publishing /joy in
joy_node's Xbox order at 20 Hz, and watches both arms' joint states."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from system.rig import System, graph_env, wait_until

pytestmark = pytest.mark.timeout(240)

ARMS = ("left", "right")
JOINTS = [f"joint_{i}" for i in range(1, 7)]
READY = [0.0, 0.3, -0.5, 0.0, 0.8, 0.0]  # out of the singular home pose
REST = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0]
STICK_UP_HALF = [0.0, 0.5, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0]  # +y at 0.02 m/s
BACK, START = 6, 7
RESET_POSITION = np.array([0.0, -0.35, 0.30])


class Pad:
    """The test's node: a gamepad on /joy, and each arm's joint states and the live arm."""

    def __init__(self, env: dict[str, str]) -> None:
        from ar4sim.graph import (
            Context,
            DurabilityPolicy,
            MultiThreadedExecutor,
            Node,
            QoSProfile,
        )

        self.context = Context(int(env["ROS_DOMAIN_ID"]), router_endpoint=env["AR4SIM_ROUTER"])
        self.node = Node(self.context, "pad", parameter_overrides={"use_sim_time": True})
        self.store = self.context.store
        self.positions: dict[str, dict[str, float]] = {arm: {} for arm in ARMS}
        self.live: list[str] = []
        self.statuses: dict[str, list[int]] = {arm: [] for arm in ARMS}
        for arm in ARMS:
            self.node.create_subscription(
                "sensor_msgs/msg/JointState", f"/{arm}/joint_states",
                lambda m, arm=arm: self._on_state(arm, m), 10)
            self.node.create_subscription(
                "moveit_msgs/msg/ServoStatus", f"/{arm}/servo_node/status",
                lambda m, arm=arm: self.statuses[arm].append(int(m.code)), 10)
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.node.create_subscription("std_msgs/msg/String", "/joystick_servo/live_arm",
                                      lambda m: self.live.append(str(m.data)), latched)
        self.joy = self.node.create_publisher("sensor_msgs/msg/Joy", "/joy", 10)
        self.trajectory = {arm: self.node.create_publisher(
            "trajectory_msgs/msg/JointTrajectory",
            f"/{arm}/joint_trajectory_controller/joint_trajectory", 10) for arm in ARMS}
        self.executor = MultiThreadedExecutor(num_threads=3)
        self.executor.add_node(self.node)
        threading.Thread(target=self.executor.spin, daemon=True).start()

    def _on_state(self, arm: str, msg: Any) -> None:
        self.positions[arm] = {**self.positions[arm],
                               **dict(zip(msg.name, msg.position, strict=True))}

    def arm(self, arm: str) -> np.ndarray:
        return np.array([self.positions[arm][j] for j in JOINTS])

    def move_to(self, arm: str, goal: list[float], seconds: int = 1) -> None:
        s = self.store
        point = s.new("trajectory_msgs/msg/JointTrajectoryPoint", positions=goal,
                      time_from_start=s.new("builtin_interfaces/msg/Duration", sec=seconds))
        self.trajectory[arm].publish(s.new("trajectory_msgs/msg/JointTrajectory",
                                           joint_names=JOINTS, points=[point]))

    def press(self, axes: list[float], buttons: tuple[int, ...] = (), seconds: float = 0.0,
              size: int = 11) -> None:
        """Publish the pad's state at 20 Hz for `seconds` (at least once)."""
        values = [1 if i in buttons else 0 for i in range(size)]
        for _ in range(max(1, int(round(seconds * 20)))):
            self.joy.publish(self.store.new("sensor_msgs/msg/Joy", axes=axes, buttons=values))
            time.sleep(0.05)

    def close(self) -> None:
        self.executor.shutdown()
        self.context.close()



def tip(q: np.ndarray) -> np.ndarray:
    from servo.helpers import servo_robot

    return servo_robot().tip_pose(q)[:3, 3]


@pytest.fixture(scope="module")
def teleop() -> Iterator[tuple[System, Pad]]:
    world = System(["annin_ar4_multi_arm", "gazebo.launch.py"], graph_env())
    moveit = System(["annin_ar4_multi_arm", "moveit.launch.py"], world.env)
    joystick = System(["annin_ar4_multi_arm", "joystick_servo.launch.py",
                       "check_collisions:=True"], world.env)
    pad = None
    try:
        world.start()
        world.wait_for_line("Activated controller 'joint_state_broadcaster'", 60.0)
        moveit.start()
        joystick.start()
        world.wait_until_controllers_active(60.0)
        pad = Pad(world.env)
        wait_until(lambda: all(all(j in pad.positions[a] for j in JOINTS) for a in ARMS),
                   20.0, "both arms' joint states")
        for arm in ARMS:
            pad.move_to(arm, READY)
        # Either arm's servo may answer first: look for both lines in the whole output.
        wait_until(lambda: all(f"servo of arm '{arm}' takes twists" in joystick.output()
                               for arm in ARMS), 90.0, "both servos taking twists")
        wait_until(lambda: all(np.allclose(pad.arm(a), READY, atol=2e-3) for a in ARMS),
                   20.0, "the ready pose")
        wait_until(lambda: moveit.output().count("You can start planning now!") == 2, 90.0,
                   "both move_groups")
        yield joystick, pad
    finally:
        if pad is not None:
            pad.close()
        joystick.close()
        moveit.close()
        world.close()


def test_the_stick_moves_the_live_arm_along_plus_y_and_back_switches_arms(
    teleop: tuple[System, Pad],
) -> None:
    joystick, pad = teleop
    wait_until(lambda: pad.live[-1:] == ["left"], 5.0, "/joystick_servo/live_arm 'left'")
    before = {arm: tip(pad.arm(arm)) for arm in ARMS}
    pad.press(STICK_UP_HALF, seconds=2.0)
    pad.press(REST, seconds=1.0)
    moved = tip(pad.arm("left")) - before["left"]
    # ≈ 0.02 m/s for 2 s; the sim may lag the wall, so the bounds are loose but the direction
    # is strict, and the other arm has not moved at all.
    assert 0.02 < moved[1] < 0.06, (moved, joystick.output())
    assert np.hypot(moved[0], moved[2]) < 0.15 * moved[1], moved
    assert np.allclose(tip(pad.arm("right")), before["right"], atol=1e-4)

    pad.press(REST, buttons=(BACK,))
    pad.press(REST, seconds=0.2)
    wait_until(lambda: pad.live[-1:] == ["right"], 5.0, "/joystick_servo/live_arm 'right'")
    joystick.wait_for_line("the pad drives arm 'right' now", 5.0)
    left_now, right_before = tip(pad.arm("left")), tip(pad.arm("right"))
    pad.press(STICK_UP_HALF, seconds=2.0)
    pad.press(REST, seconds=1.0)
    assert 0.02 < (tip(pad.arm("right")) - right_before)[1] < 0.06
    assert np.allclose(tip(pad.arm("left")), left_now, atol=1e-4)


def test_a_pad_with_too_few_axes_is_refused_and_the_arm_holds(
    teleop: tuple[System, Pad],
) -> None:
    joystick, pad = teleop
    live = pad.live[-1]
    before = pad.arm(live)
    pad.press([0.0, 0.5, 1.0, 0.0], seconds=1.0)
    joystick.wait_for_line("ignoring /joy: the Xbox mapping reads 6 axes", 5.0)
    assert np.allclose(pad.arm(live), before, atol=1e-4)


def test_start_moves_the_live_arm_to_the_reset_pose(teleop: tuple[System, Pad]) -> None:
    joystick, pad = teleop
    live = pad.live[-1]
    pad.press(REST, buttons=(START,))
    pad.press(REST, seconds=0.2)
    joystick.wait_for_line(f"arm '{live}' reset; servo runs again", 60.0)
    assert np.allclose(tip(pad.arm(live)), RESET_POSITION, atol=0.005), (
        tip(pad.arm(live)), joystick.output())


def test_driving_one_arm_at_the_other_stops_short_of_it(teleop: tuple[System, Pad]) -> None:
    # Last of the module: it leaves the arms facing each other.
    joystick, pad = teleop
    if pad.live[-1] != "left":
        pad.press(REST, buttons=(BACK,))
        pad.press(REST, seconds=0.2)
        wait_until(lambda: pad.live[-1:] == ["left"], 5.0, "the left arm live")
        # The switch sent the right arm's servo a zero twist: let it go stale (0.5 s) before
        # commanding that arm's controller directly, or servo's hold would replace the goal.
        time.sleep(1.5)
    # The arms stand 1 m apart on x; turned to face each other, their tips are 0.17 m apart.
    facing = {"left": [-1.57, 0.3, -0.5, 0.0, 0.8, 0.0], "right": [1.57, 0.3, -0.5, 0.0, 0.8, 0.0]}
    for arm, goal in facing.items():
        pad.move_to(arm, goal, seconds=3)
    wait_until(lambda: all(np.allclose(pad.arm(a), facing[a], atol=2e-3) for a in ARMS),
               20.0, "the arms facing each other")
    start = tip(pad.arm("left"))
    pad.statuses["left"].clear()
    pad.press([-1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0], seconds=6.0)  # +x at 0.04 m/s
    pad.press(REST, seconds=1.0)
    travelled = tip(pad.arm("left"))[0] - start[0]
    # 0.24 m were asked for; servo slowed as the gap closed and held short of contact.
    assert 0.01 < travelled < 0.12, (travelled, joystick.output())
    assert 4 in pad.statuses["left"], pad.statuses["left"]  # DECELERATE_FOR_COLLISION
    assert not validity_contacts(pad, "left"), "the left arm touches the right one"


def validity_contacts(pad: Pad, arm: str) -> list[tuple[str, str]]:
    """Return the contacts move_group's scene (the other arm in it) finds for `arm` now."""
    client = pad.node.create_client("moveit_msgs/srv/GetStateValidity",
                                    f"/{arm}/check_state_validity")
    assert client.wait_for_service(timeout_s=10.0)
    s = pad.store
    request = client.new_request(group_name="ar_manipulator")
    request.robot_state.joint_state = s.new(
        "sensor_msgs/msg/JointState", name=JOINTS, position=list(pad.arm(arm)))
    answer = client.call(request, timeout_s=10.0)
    return [(str(c.contact_body_1), str(c.contact_body_2)) for c in answer.contacts]
