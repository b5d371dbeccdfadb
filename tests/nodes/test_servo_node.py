"""servo_node on the one-arm sim, as a user runs it: annin_ar4_gazebo's gazebo.launch.py, then
annin_ar4_moveit_config's moveit.launch.py with `moveit_servo:=True`; a client in this process
switches servo to TWIST and streams a twist, and the arm's joint states show the tip moving
along it."""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from system.rig import System, graph_env, wait_until

pytestmark = pytest.mark.timeout(150)

SERVO_READY = "Servo initialized successfully"
JOINTS = [f"joint_{i}" for i in range(1, 7)]
# Out of the home pose, which is singular (joint_5 = 0: the wrist axes line up).
READY = [0.0, 0.3, -0.5, 0.0, 0.8, 0.0]
TWIST_TYPE = 1


class Client:
    """The test's node on the system's graph, on sim time so its stamps match servo's clock."""

    def __init__(self, env: dict[str, str]) -> None:
        from ar4sim.graph import Context, MultiThreadedExecutor, Node

        self.context = Context(int(env["ROS_DOMAIN_ID"]), router_endpoint=env["AR4SIM_ROUTER"])
        self.node = Node(self.context, "servo_test_client",
                         parameter_overrides={"use_sim_time": True})
        self.store = self.context.store
        self.positions: dict[str, float] = {}
        self.statuses: list[int] = []
        self.node.create_subscription("sensor_msgs/msg/JointState", "/joint_states",
                                      self._on_state, 10)
        self.node.create_subscription("moveit_msgs/msg/ServoStatus", "/servo_node/status",
                                      lambda m: self.statuses.append(int(m.code)), 10)
        self.twist_pub = self.node.create_publisher("geometry_msgs/msg/TwistStamped",
                                                    "/servo_node/delta_twist_cmds", 10)
        self.trajectory_pub = self.node.create_publisher(
            "trajectory_msgs/msg/JointTrajectory", "/joint_trajectory_controller/joint_trajectory",
            10)
        self.executor = MultiThreadedExecutor(num_threads=4)
        self.executor.add_node(self.node)
        threading.Thread(target=self.executor.spin, daemon=True).start()

    def _on_state(self, msg: Any) -> None:
        self.positions = {**self.positions, **dict(zip(msg.name, msg.position, strict=True))}

    def arm(self) -> np.ndarray:
        return np.array([self.positions[j] for j in JOINTS])

    def move_to(self, goal: list[float], seconds: int) -> None:
        s = self.store
        point = s.new("trajectory_msgs/msg/JointTrajectoryPoint", positions=goal,
                      time_from_start=s.new("builtin_interfaces/msg/Duration", sec=seconds))
        self.trajectory_pub.publish(s.new("trajectory_msgs/msg/JointTrajectory",
                                          joint_names=JOINTS, points=[point]))

    def twist(self, vy: float = 0.0, vx: float = 0.0, frame: str = "base_link") -> None:
        s = self.store
        self.twist_pub.publish(s.new(
            "geometry_msgs/msg/TwistStamped",
            header=s.new("std_msgs/msg/Header", stamp=self.node.get_clock().now().to_msg(),
                         frame_id=frame),
            twist=s.new("geometry_msgs/msg/Twist",
                        linear=s.new("geometry_msgs/msg/Vector3", x=vx, y=vy))))

    def switch_to_twist(self) -> bool:
        client = self.node.create_client("moveit_msgs/srv/ServoCommandType",
                                         "/servo_node/switch_command_type")
        assert client.wait_for_service(timeout_s=10.0), "no /servo_node/switch_command_type"
        answer = client.call(client.new_request(command_type=TWIST_TYPE), timeout_s=10.0)
        return bool(answer.success)

    def close(self) -> None:
        self.executor.shutdown()
        self.context.close()



@pytest.fixture(scope="module")
def servo() -> Iterator[tuple[System, Client]]:
    world = System(["annin_ar4_gazebo", "gazebo.launch.py"], graph_env())
    moveit = System(["annin_ar4_moveit_config", "moveit.launch.py", "use_sim_time:=True",
                     "moveit_servo:=True"], world.env)
    client = None
    try:
        world.start()
        # MoveIt's launch takes longest; servo needs only joint states to start.
        world.wait_for_line("Activated controller 'joint_state_broadcaster'", 60.0)
        moveit.start()
        world.wait_for_line("Activated controller 'joint_trajectory_controller'", 60.0)
        client = Client(world.env)
        wait_until(lambda: all(j in client.positions for j in JOINTS), 20.0, "joint states")
        client.move_to(READY, 1)
        moveit.wait_for_line(SERVO_READY, 60.0)
        wait_until(lambda: np.allclose(client.arm(), READY, atol=2e-3), 20.0, "the ready pose")
        assert client.switch_to_twist(), moveit.output()
        yield moveit, client
    finally:
        if client is not None:
            client.close()
        moveit.close()
        world.close()


def tip(q: np.ndarray) -> np.ndarray:
    from servo.helpers import servo_robot

    return servo_robot().tip_pose(q)[:3, 3]


def stream(client: Client, seconds: float, **twist: Any) -> None:
    for _ in range(int(round(seconds * 20))):  # 20 Hz, as the joystick node does
        client.twist(**twist)
        time.sleep(0.05)


def test_a_streamed_plus_y_twist_moves_the_end_effector_along_plus_y(
    servo: tuple[System, Client],
) -> None:
    moveit, client = servo
    before = tip(client.arm())
    stream(client, 2.0, vy=0.02)
    # The last twist acts until it is stale (0.5 s), then servo halts and the arm settles.
    time.sleep(1.5)
    moved = tip(client.arm()) - before
    # ≈ 0.02 m/s for 2 s of twists plus their 0.5 s timeout; the sim may run slower than
    # wall time, so only the direction and a lower bound are strict.
    assert 0.02 < moved[1] < 0.06, (moved, moveit.output())
    assert math.hypot(moved[0], moved[2]) < 0.1 * moved[1], moved
    assert 0 in client.statuses and -1 not in client.statuses
    settled = client.arm()
    time.sleep(0.5)
    assert np.allclose(client.arm(), settled, atol=1e-4)  # halted, not drifting


def test_a_twist_in_an_unknown_frame_is_invalid_logged_and_the_arm_holds(
    servo: tuple[System, Client],
) -> None:
    moveit, client = servo
    before = client.arm()
    client.statuses.clear()
    stream(client, 0.5, vy=0.02, frame="no_such_frame")
    time.sleep(0.3)
    assert -1 in client.statuses, client.statuses
    line = moveit.wait_for_line("unknown frame 'no_such_frame'", 5.0)
    assert "servo_node" in line
    assert np.allclose(client.arm(), before, atol=1e-4)


def test_pausing_silences_servo_and_resuming_brings_its_status_back(
    servo: tuple[System, Client],
) -> None:
    _moveit, client = servo
    pause = client.node.create_client("std_srvs/srv/SetBool", "/servo_node/pause_servo")
    assert pause.wait_for_service(timeout_s=10.0)
    answer = pause.call(pause.new_request(data=True), timeout_s=10.0)
    assert answer.success and answer.message == "Servoing disabled"
    time.sleep(0.2)  # statuses already on their way
    client.statuses.clear()
    before = client.arm()
    stream(client, 0.5, vy=0.02)
    assert client.statuses == []  # paused: no status at all, and no motion
    assert np.allclose(client.arm(), before, atol=1e-4)
    answer = pause.call(pause.new_request(data=False), timeout_s=10.0)
    assert answer.success and answer.message == "Servoing enabled"
    wait_until(lambda: len(client.statuses) > 0, 5.0, "a status after resuming")
