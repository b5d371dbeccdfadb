"""Two hosts (network namespaces joined by a veth pair): the dual-arm world and `ar4sim router`
on one; on the other the CLI, the viewer and an rclpy client driving /left, all through the
router, as docs/multi-host.md has a user do it on two machines."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
import yaml

from system.netns import Hosts
from system.rig import PrintedLines, graph_env

pytestmark = pytest.mark.timeout(180)

REPO = Path(__file__).resolve().parents[2]
SEND_TRAJECTORY = REPO / "examples" / "rclpy" / "send_trajectory.py"
GOAL = [0.3, -0.2, 0.2, 0.0, 0.4, 0.0]
VIEWER_PROBE = """
import sys, time
from ar4sim.graph import Context
from ar4sim.viewer.app import Viewer, ViewerOptions
with Context() as context:
    viewer = Viewer(context, ViewerOptions(port=8080))  # the desk host has it free
    deadline = time.monotonic() + 60
    while sorted(viewer.robot_labels()) != ["left", "right"] and time.monotonic() < deadline:
        time.sleep(0.1)
    print("drawn:", " ".join(sorted(viewer.robot_labels())), flush=True)
    viewer.close()
"""


@pytest.fixture(scope="module")
def hosts() -> Iterator[Hosts]:
    reason = Hosts.skip_reason()
    if reason is not None:
        pytest.skip(f"two hosts need network namespaces: {reason}")
    with Hosts() as made:
        yield made


def stop(proc: subprocess.Popen[str]) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def test_the_cli_the_viewer_and_an_rclpy_client_on_another_host_reach_the_world(
        hosts: Hosts) -> None:
    base = graph_env()
    python = [sys.executable, "-m", "ar4sim"]
    # The world's host: the router on loopback (for its own processes) and on the link.
    world_env = {**base, "AR4SIM_ROUTER": "tcp/127.0.0.1:7447"}
    router = hosts.popen(hosts.world, [*python, "router", "--listen", "tcp/127.0.0.1:7447",
                                       "--listen", f"tcp/{hosts.world_ip}:7447"],
                         world_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    launch = None
    try:
        PrintedLines(router, "router").wait_for_line("listening on", 20)
        launch = hosts.popen(hosts.world, [*python, "launch", "annin_ar4_multi_arm",
                                           "gazebo.launch.py"], world_env,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             start_new_session=True)
        PrintedLines(launch, "launch").wait_for_line("ready:", 90)
        # The other host knows the world's host by its address alone.
        desk_env = {**base, "AR4SIM_ROUTER": f"tcp/{hosts.world_ip}:7447"}
        echo = hosts.run(hosts.desk, [*python, "topic", "echo", "/left/joint_states", "--once"],
                         desk_env, 60)
        assert echo.returncode == 0, echo.stderr
        state = yaml.safe_load(echo.stdout.split("\n---")[0])
        assert "joint_1" in state["name"], echo.stdout
        drawn = hosts.run(hosts.desk, [sys.executable, "-c", VIEWER_PROBE], desk_env, 90)
        assert "drawn: left right" in drawn.stdout, drawn.stdout + drawn.stderr
        sender = hosts.run(hosts.desk, [*python, "python", str(SEND_TRAJECTORY),
                                        *(str(v) for v in GOAL)], desk_env, 60)
        assert sender.returncode == 0 and "error_code: 0" in sender.stdout, \
            sender.stdout + sender.stderr
        after = hosts.run(hosts.desk, [*python, "topic", "echo", "/left/joint_states",
                                       "--once"], desk_env, 60)
        moved = yaml.safe_load(after.stdout.split("\n---")[0])
        positions = dict(zip(moved["name"], moved["position"], strict=True))
        assert [positions[f"joint_{i}"] for i in range(1, 7)] == pytest.approx(GOAL, abs=0.02)
    finally:
        if launch is not None:
            os.killpg(launch.pid, signal.SIGINT) if launch.poll() is None else None
            try:
                launch.wait(20)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)
                launch.wait()
        stop(router)
