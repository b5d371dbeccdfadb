"""The plain rclpy examples, each run as its own process by `ar4sim python`, meet each other and
the `ar4sim` verbs on one graph, as the ROS 2 tutorials' nodes meet each other and `ros2`.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import yaml

from ar4sim.description.kinematics import KinematicTree
from ar4sim.graph import Context, Node, QoSProfile, ReliabilityPolicy
from system.checks import robot_description, transform_matrix
from system.rig import ARM_JOINTS, PrintedLines, positions, start_system

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples" / "rclpy"


class Example:
    """One example script running under `python -m ar4sim python`, its output read line by line."""

    def __init__(self, script: str, *args: str, env: dict[str, str] | None = None) -> None:
        self.argv = [sys.executable, "-m", "ar4sim", "python", str(EXAMPLES / script), *args]
        self.proc = subprocess.Popen(
            self.argv, cwd=REPO, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, text=True, env=env,
        )
        self.printed = PrintedLines(self.proc, " ".join(self.argv[3:]))
        self.lines = self.printed.lines
        self.seen = self.printed.seen

    def output(self) -> str:
        """Return everything the script printed so far."""
        return self.printed.output()

    def wait_for(self, text: str, timeout_s: float = 20.0) -> str:
        """Return the first printed line holding `text`; fail if none comes in time."""
        return self.printed.wait_for_line(text, timeout_s)

    def finish(self, timeout_s: float = 20.0) -> int:
        """Return the exit code once the script ends by itself."""
        try:
            code = self.proc.wait(timeout_s)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            raise AssertionError(f"still running after {timeout_s} s:\n{self.output()}") from None
        self.printed.join(5)
        return code

    def interrupt(self) -> int:
        """Press Ctrl-C and return the exit code."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
        return self.finish(10.0)

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


@pytest.fixture
def run() -> Iterator[type[Example]]:
    """Start examples; kill whatever is still running at the end."""
    started: list[Example] = []

    class Tracked(Example):
        def __init__(self, script: str, *args: str, env: dict[str, str] | None = None) -> None:
            super().__init__(script, *args, env=env)
            started.append(self)

    yield Tracked
    for example in started:
        example.kill()


def ar4sim(*args: str, timeout_s: float = 30.0) -> subprocess.CompletedProcess[str]:
    done = subprocess.run(
        [sys.executable, "-m", "ar4sim", *args], cwd=REPO, capture_output=True, text=True,
        timeout=timeout_s, stdin=subprocess.DEVNULL,
    )
    assert done.returncode == 0, f"ar4sim {' '.join(args)}:\n{done.stdout}\n{done.stderr}"
    return done


def test_talker_and_listener_hear_each_other_and_topic_echo_hears_the_talker(run) -> None:
    talker = run("talker.py")
    listener = run("listener.py")
    talker.wait_for('Publishing: "Hello World: ')
    listener.wait_for('I heard: "Hello World: ')
    echoed = ar4sim("topic", "echo", "/chatter", "--once", "--timeout", "20")
    assert yaml.safe_load(echoed.stdout.split("\n---")[0])["data"].startswith("Hello World: ")
    assert talker.interrupt() == 0, talker.output()
    assert listener.interrupt() == 0, listener.output()


def test_service_server_answers_the_client_and_service_call(run) -> None:
    server = run("add_two_ints_server.py")
    client = run("add_two_ints_client.py", "2", "3")
    client.wait_for("Result of add_two_ints: for 2 + 3 = 5")
    assert client.finish() == 0, client.output()
    server.wait_for("Incoming request: a: 2 b: 3")
    called = ar4sim("service", "call", "/add_two_ints", "example_interfaces/srv/AddTwoInts",
                    "{a: 40, b: 2}", "--timeout", "20")
    assert "sum=42" in called.stdout, called.stdout
    assert server.interrupt() == 0, server.output()


def test_action_server_serves_the_client_and_send_goal(run) -> None:
    server = run("fibonacci_action_server.py")
    client = run("fibonacci_action_client.py", "5")
    client.wait_for("Result: [0, 1, 1, 2, 3, 5]")
    assert client.finish() == 0, client.output()
    # The goal's response and its first feedback travel apart (a reply and a topic), so either
    # may be printed first, as with rclpy on DDS.
    printed = client.output()
    assert "Goal accepted :)" in printed and "Received feedback: [0, 1, 1]" in printed, printed
    sent = ar4sim("action", "send_goal", "/fibonacci", "example_interfaces/action/Fibonacci",
                  "{order: 5}", "--timeout", "20")
    result = sent.stdout.split("Result:", 1)[1].split("Goal finished with status:", 1)
    assert yaml.safe_load(result[0].strip()) == {"sequence": [0, 1, 1, 2, 3, 5]}, sent.stdout
    assert result[1].strip() == "SUCCEEDED", sent.stdout
    assert server.interrupt() == 0, server.output()


def test_a_sim_time_timer_ticks_per_simulated_second(run) -> None:
    timer = run("sim_time_timer.py", "--ros-args", "-p", "use_sim_time:=true")
    timer.wait_for("use_sim_time: True")
    ticks: list[tuple[float, float]] = []
    # The clock runs ten times faster than the wall: 50 ms of sim time every 5 ms.
    with Context() as ctx:
        node = Node(ctx, "test_clock")
        clock = node.create_publisher(
            "rosgraph_msgs/msg/Clock", "/clock",
            QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT))
        sim_ns = 0
        deadline = time.monotonic() + 30
        while len(ticks) < 3 and time.monotonic() < deadline:
            sim_ns += 50_000_000
            msg = ctx.store.new("rosgraph_msgs/msg/Clock")
            msg.clock.sec, msg.clock.nanosec = divmod(sim_ns, 1_000_000_000)
            clock.publish(msg)
            time.sleep(0.005)
            while not timer.lines.empty():
                line = timer.lines.get_nowait()
                timer.seen.append(line)
                if "tick at " in line:
                    sim_s, wall_s = line.split("tick at ", 1)[1].split(" s, wall ")
                    ticks.append((float(sim_s), float(wall_s.rstrip(" s"))))
        node.destroy_node()
    assert len(ticks) >= 3, timer.output()
    sim_steps = [b[0] - a[0] for a, b in zip(ticks, ticks[1:], strict=False)]
    wall_steps = [b[1] - a[1] for a, b in zip(ticks, ticks[1:], strict=False)]
    assert all(0.9 <= s <= 1.2 for s in sim_steps), ticks
    assert all(w < 0.6 for w in wall_steps), ticks  # a wall-clock timer would take 1 s
    assert timer.interrupt() == 0, timer.output()


TF_PROBE = """
import json

import rclpy
import tf2_ros
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.time import Time

rclpy.init()
node = Node("tf_probe")
buffer = tf2_ros.Buffer()
listener = tf2_ros.TransformListener(buffer, node, spin_thread=True)
seen = buffer.lookup_transform("base_link", "link_6", Time(), timeout=Duration(seconds=10))
t, r = seen.transform.translation, seen.transform.rotation
print(json.dumps({"translation": {"x": t.x, "y": t.y, "z": t.z},
                  "rotation": {"x": r.x, "y": r.y, "z": r.z, "w": r.w}}), flush=True)
rclpy.shutdown()
"""


def test_send_trajectory_moves_the_left_arm_and_tf2_ros_sees_it(run, tmp_path: Path) -> None:
    system = start_system(["annin_ar4_multi_arm", "gazebo.launch.py"])
    try:
        goal = [0.3, -0.2, 0.2, 0.0, 0.4, 0.0]
        sender = run("send_trajectory.py", *(str(v) for v in goal), env=system.env)
        sender.wait_for("error_code: 0", timeout_s=30)
        assert sender.finish() == 0, sender.output()
        states = system.echo_once("/left/joint_states")
        assert positions(states, ARM_JOINTS) == pytest.approx(goal, abs=0.02)

        # A TransformListener in /left, remapped as the launch remaps the arm's own nodes.
        probe = tmp_path / "tf_probe.py"
        probe.write_text(TF_PROBE)
        listener = run(str(probe), "--ros-args", "-r", "__ns:=/left", "-r", "/tf:=tf",
                       "-r", "/tf_static:=tf_static", env=system.env)
        seen = json.loads(listener.wait_for('{"translation"'))
        assert listener.finish() == 0, listener.output()
        tree = KinematicTree(robot_description(system, "/left"))
        q = dict(zip(states["name"], map(float, states["position"]), strict=True))
        poses = tree.forward({name: value for name, value in q.items() if name in tree.joint_names})
        expected = np.linalg.inv(poses["base_link"]) @ poses["link_6"]
        np.testing.assert_allclose(transform_matrix(seen), expected, atol=1e-3)
    finally:
        system.close()
