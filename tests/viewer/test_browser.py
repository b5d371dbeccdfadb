"""The viewer's page in a real browser: two yellow arms apart, and a joint slider moves one."""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from ar4sim.graph import Context
from ar4sim.viewer.app import Viewer, ViewerOptions

from .arms_rig import ArmsRig
from .browser import Browser, ensure_chromium
from .page import arm_sliders, click_slider, scene_blobs, settled_picture
from .pictures import yellow_mask

pytestmark = [pytest.mark.timeout(120), pytest.mark.browser]


@dataclass
class Page:
    rig: ArmsRig
    viewer: Viewer
    browser: Browser


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Page]:
    import socket

    binary = ensure_chromium()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    context = Context()
    rig = ArmsRig(context, Path(tmp_path_factory.mktemp("rig")))
    viewer = Viewer(context, ViewerOptions(port=port))
    browser = Browser(binary)
    try:
        deadline = time.monotonic() + 20
        while len(viewer.robot_labels()) < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert sorted(viewer.robot_labels()) == ["left", "right"]
        browser.open(viewer.url)
        yield Page(rig, viewer, browser)
    finally:
        browser.close()
        viewer.close()
        rig.close()
        context.close()


def test_the_viewer_binds_to_loopback_and_says_where(page: Page) -> None:
    assert page.viewer.url.startswith("http://127.0.0.1:")
    assert page.browser.evaluate("document.title") is not None


def test_the_page_shows_two_yellow_arms_apart(page: Page) -> None:
    # The first test to draw waits for a cold browser: software WebGL compiles its shaders and
    # viser fades new shapes in, so the arms are measured once the picture has settled.
    scene_blobs(page.browser, until=lambda b: len(b) == 2, timeout_s=45.0)
    settled_picture(page.browser)
    blobs = scene_blobs(page.browser)
    assert len(blobs) == 2, blobs
    left, right = blobs
    # Drawn apart: a clear gap of background between them, each a substantial picture.
    assert right.first - left.last > 100, blobs
    assert min(left.pixels, right.pixels) > 1500, blobs
    # The arms stand symmetric about the view's centre line (x = ∓0.5 m, camera at x = 0).
    width = page.browser.width * 0.72
    middle = page.browser.width / 2
    assert left.centre < middle < right.centre < width


def test_a_joint_slider_moves_the_arm_in_the_picture(page: Page) -> None:
    browser, left_arm = page.browser, page.rig.arms["/left"]
    before = scene_blobs(browser, until=lambda b: len(b) == 2)
    picture_before = settled_picture(browser)
    browser.wait_for("document.body.innerText.includes('joint_trajectory_controller')")
    track = arm_sliders(browser, "left")[0]  # joint_1, base yaw
    click_slider(browser, track, 0.62)
    deadline = time.monotonic() + 20
    while not left_arm.goals and time.monotonic() < deadline:
        time.sleep(0.05)
    assert left_arm.goals, "the slider sent no goal to the left arm's trajectory controller"
    goal = left_arm.goals[-1]
    assert sorted(goal) == [f"joint_{i}" for i in range(1, 7)]
    assert goal["joint_1"] == pytest.approx(-2.96706 + 0.62 * 2 * 2.96706, abs=0.15)
    assert not page.rig.arms["/right"].goals
    # The arm turns to the goal; wait until it is there, then compare the pictures.
    deadline = time.monotonic() + 15
    while abs(left_arm.positions()["joint_1"] - goal["joint_1"]) > 1e-3:
        assert time.monotonic() < deadline, "the stand-in controller never reached the goal"
        time.sleep(0.1)
    picture_after = settled_picture(browser)
    after = scene_blobs(browser)
    assert len(after) >= 1
    half = browser.width // 2
    # Rendering on the CPU dithers the grid and shadows a little: compare the yellow alone.
    moved = yellow_mask(picture_before) ^ yellow_mask(picture_after)
    left_changed = moved[:, :half].sum()
    right_changed = moved[:, half:int(browser.width * 0.72)].sum()
    assert left_changed > 1000, "the left arm did not move in the picture"
    assert right_changed < left_changed / 5, "the right arm moved too"
    assert after[0].first != before[0].first or after[0].last != before[0].last
