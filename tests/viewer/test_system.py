"""The viewer on the running dual-arm system, started as `make run` starts it (viewer.launch.py:
the seed's gazebo.launch.py plus rviz2): both arms on the page, apart, a joint slider turning
the left arm through its real trajectory controller, and a snapshot of the same world taken
by another process.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ar4sim.graph import Context, Node, SingleThreadedExecutor
from ar4sim.graph.qos import qos_profile_sensor_data

from .browser import Browser, ensure_chromium
from .page import arm_sliders, click_slider, scene_blobs, settled_picture
from .pictures import yellow_blobs, yellow_mask

REPO = Path(__file__).resolve().parents[2]
URL = re.compile(r"the viewer is at (http://\S+)")

pytestmark = [pytest.mark.timeout(150), pytest.mark.browser]


def _until(condition: Callable[[], Any], timeout_s: float, what: str | Callable[[], str],
           log: Path) -> Any:
    """Return condition()'s first true value; fail saying `what` (a text, or made at the end)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.2)
    said = what() if callable(what) else what
    pytest.fail(f"{said} within {timeout_s} s; launch output:\n{log.read_text()[-3000:]}")


def _own_graph() -> dict[str, str]:
    """Return this environment with a random domain and a free router port on loopback."""
    import random
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return {**os.environ, "ROS_DOMAIN_ID": str(random.randint(1, 232)),
            "AR4SIM_ROUTER": f"tcp/127.0.0.1:{port}"}


def test_the_page_during_a_run_shows_both_arms_and_moves_one(
    free_port: int, tmp_path: Path
) -> None:
    binary = ensure_chromium()
    log = tmp_path / "launch.log"
    # A graph of its own, as a user's second terminal meets a fresh system: nothing that the
    # long test session left on its shared router port weighs on what this test sees.
    env = _own_graph()
    launch = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "launch", "annin_ar4_multi_arm", "viewer.launch.py",
         f"viewer_port:={free_port}"],
        stdout=log.open("w"), stderr=subprocess.STDOUT, cwd=REPO, env=env,
    )
    context = Context(int(env["ROS_DOMAIN_ID"]), router_endpoint=env["AR4SIM_ROUTER"])
    probe = Node(context, "probe")
    joints: dict[str, float] = {}
    probe.create_subscription(
        "sensor_msgs/msg/JointState", "/left/joint_states",
        lambda m: joints.update(zip(m.name, m.position, strict=False)), qos_profile_sensor_data)
    executor = SingleThreadedExecutor()
    executor.add_node(probe)
    browser = Browser(binary)
    try:
        match = _until(lambda: URL.search(log.read_text()), 30, "rviz2 printed no address", log)
        url = match.group(1)
        assert url == f"http://127.0.0.1:{free_port}/"
        browser.open(url)
        _until(lambda: browser.evaluate(
            "document.body.innerText.split('joint_trajectory_controller\\tactive').length > 2"),
            60, "both trajectory controllers were not shown active", log)
        blobs = scene_blobs(browser, until=lambda b: len(b) == 2)
        assert len(blobs) == 2 and blobs[1].first - blobs[0].last > 100, blobs
        before = settled_picture(browser)
        click_slider(browser, arm_sliders(browser, "left")[0], 0.62)
        goal = -2.96706 + 0.62 * 2 * 2.96706

        def arrived() -> bool:
            executor.spin_once(timeout_s=0.05)
            return abs(joints.get("joint_1", 0.0) - goal) < 0.05

        _until(arrived, 30, lambda: f"joint_1 never reached {goal:.3f} (at {joints})", log)
        after = settled_picture(browser)
        moved = yellow_mask(before) ^ yellow_mask(after)
        half = browser.width // 2
        assert moved[:, :half].sum() > 1000
        assert moved[:, half:int(browser.width * 0.72)].sum() < moved[:, :half].sum() / 5
        # The same run, drawn headless by another process from the world's scene service.
        snapshot = subprocess.run(
            [sys.executable, "-m", "ar4sim", "snapshot", "-o", str(tmp_path / "x.png")],
            capture_output=True, text=True, timeout=60, cwd=REPO, env=env)
        assert snapshot.returncode == 0, snapshot.stderr
        from PIL import Image

        picture = np.asarray(Image.open(tmp_path / "x.png").convert("RGB"))
        assert len(yellow_blobs(picture)) == 2
    finally:
        browser.close()
        executor.shutdown()
        context.close()
        launch.send_signal(signal.SIGINT)
        try:
            launch.wait(timeout=30)
        except subprocess.TimeoutExpired:
            launch.kill()
            launch.wait()
