"""The viewer on the running dual-arm system (the seed's launch file): both arms on the page,
apart, a joint slider turning the left arm through its real trajectory controller, and a
snapshot of the same world from another process.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from ar4sim.graph import Context
from ar4sim.viewer.app import Viewer, ViewerOptions

from .browser import Browser, ensure_chromium
from .page import arm_sliders, click_slider, scene_blobs
from .pictures import yellow_blobs, yellow_mask

REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.timeout(150)


def test_the_page_during_a_run_shows_both_arms_and_moves_one(
    free_port: int, tmp_path: Path
) -> None:
    binary = ensure_chromium()
    launch = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "launch", "annin_ar4_multi_arm", "gazebo.launch.py"],
        stdout=(tmp_path / "launch.log").open("w"), stderr=subprocess.STDOUT, cwd=REPO,
        env=dict(os.environ),
    )
    context = Context()
    viewer = Viewer(context, ViewerOptions(port=free_port))
    browser = Browser(binary)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            left = viewer.feed.robot("/left")
            if left is not None and any(c.name == "joint_trajectory_controller"
                                        and c.state == "active" for c in left.controllers):
                break
            time.sleep(0.2)
        else:
            pytest.fail("the left arm's trajectory controller never became active: "
                        + (tmp_path / "launch.log").read_text()[-3000:])
        assert sorted(viewer.robot_labels()) == ["left", "right"]
        browser.open(viewer.url)
        blobs = scene_blobs(browser, until=lambda b: len(b) == 2)
        assert len(blobs) == 2 and blobs[1].first - blobs[0].last > 100, blobs
        before = browser.screenshot()
        browser.wait_for("document.body.innerText.includes('joint_trajectory_controller')")
        click_slider(browser, arm_sliders(browser, "left")[0], 0.62)
        goal = -2.96706 + 0.62 * 2 * 2.96706
        deadline = time.monotonic() + 30
        while abs(left.joint_positions.get("joint_1", 0.0) - goal) > 0.05:
            assert time.monotonic() < deadline, f"joint_1 at {left.joint_positions}"
            time.sleep(0.2)
        time.sleep(1.0)
        after = browser.screenshot()
        moved = yellow_mask(before) ^ yellow_mask(after)
        half = browser.width // 2
        assert moved[:, :half].sum() > 1000
        assert moved[:, half:int(browser.width * 0.72)].sum() < moved[:, :half].sum() / 5
        # The same run, drawn headless by another process from the world's scene service.
        snapshot = subprocess.run(
            [sys.executable, "-m", "ar4sim", "snapshot", "-o", str(tmp_path / "x.png")],
            capture_output=True, text=True, timeout=60, cwd=REPO, env=dict(os.environ))
        assert snapshot.returncode == 0, snapshot.stderr
        from PIL import Image

        picture = np.asarray(Image.open(tmp_path / "x.png").convert("RGB"))
        assert len(yellow_blobs(picture)) == 2
    finally:
        browser.close()
        viewer.close()
        context.close()
        launch.send_signal(signal.SIGINT)
        try:
            launch.wait(timeout=30)
        except subprocess.TimeoutExpired:
            launch.kill()
            launch.wait()
