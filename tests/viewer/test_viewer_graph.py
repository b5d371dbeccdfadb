"""The viewer on a graph, without a browser: it draws both arms where the world put them,
sends the scripted wave, the gripper's open and close, and publishes the goal marker's pose.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ar4sim.graph import Context, Node, SingleThreadedExecutor
from ar4sim.viewer.app import Viewer, ViewerOptions
from ar4sim.viewer.demo_motion import WAVE

from .arms_rig import ArmsRig

pytestmark = pytest.mark.timeout(60)


def _wait(condition: Callable[[], Any], timeout_s: float = 15.0) -> Any:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError("condition never held")


@pytest.fixture
def running(tmp_path: Path, free_port: int) -> Iterator[tuple[ArmsRig, Viewer, Context]]:
    context = Context()
    rig = ArmsRig(context, tmp_path)
    viewer = Viewer(context, ViewerOptions(port=free_port, demo_motion=True))
    try:
        _wait(lambda: len(viewer.robot_labels()) == 2)
        yield rig, viewer, context
    finally:
        viewer.close()
        rig.close()
        context.close()


def test_arms_are_placed_by_the_world_and_waved(running: tuple[ArmsRig, Viewer, Context]) -> None:
    rig, viewer, _ = running
    # Each robot's root frame stands at its model's pose (-0.5 and +0.5 m in x).
    for namespace, x in (("/left", -0.5), ("/right", 0.5)):
        drawing = viewer._robots[namespace].drawing
        _wait(lambda d=drawing: d._root_sent is not None and d._root_sent[0, 3] != 0.0)
        np.testing.assert_allclose(drawing.root.position, (x, 0.0, 0.0), atol=1e-9)
    left, right = rig.arms["/left"], rig.arms["/right"]
    _wait(lambda: left.trajectories and right.trajectories)
    assert [t for _, t in left.trajectories[0]] == [t for _, t in WAVE]
    assert left.trajectories[0][0][0][0] == pytest.approx(0.6)
    assert right.trajectories[0][0][0][0] == pytest.approx(-0.6)  # mirrored
    time.sleep(0.5)
    assert len(left.trajectories) == 1  # the wave is sent once …
    assert viewer.demo is not None
    viewer.demo.new_pages(1)  # … and again for each page that opens
    _wait(lambda: len(left.trajectories) == 2 and len(right.trajectories) == 2)


def test_gripper_buttons_and_goal_marker(running: tuple[ArmsRig, Viewer, Context]) -> None:
    rig, viewer, context = running
    panel = viewer.panel("/left")
    _wait(lambda: panel.robot.controllers)
    panel.open_button.value = True
    _wait(lambda: rig.arms["/left"].gripper_goals)
    panel.close_button.value = True
    _wait(lambda: len(rig.arms["/left"].gripper_goals) == 2)
    assert rig.arms["/left"].gripper_goals == [pytest.approx(0.014), pytest.approx(0.0)]
    # The marker rides on the left end effector, left of the middle and above the table.
    _wait(lambda: panel.goal_marker.visible)
    assert panel.goal_marker.position[0] < 0 and panel.goal_marker.position[2] > 0.2
    heard: list[Any] = []
    probe = Node(context, "probe")
    probe.create_subscription("geometry_msgs/msg/PoseStamped", "/left/viewer/end_effector_goal",
                              heard.append, 10)
    executor = SingleThreadedExecutor()
    executor.add_node(probe)
    time.sleep(0.3)
    panel.goal_marker.position = (-0.4, 0.1, 0.5)
    panel._on_goal_moved(None)  # what viser calls when the user drags the marker
    deadline = time.monotonic() + 10
    while not heard and time.monotonic() < deadline:
        executor.spin_once(timeout_s=0.1)
    assert heard and heard[0].header.frame_id == "world"
    assert (heard[0].pose.position.x, heard[0].pose.position.z) == pytest.approx((-0.4, 0.5))
    with pytest.raises(Exception, match="no arm of namespace '/middle'"):
        viewer.panel("/middle")


def test_grid_and_frame_axes_toggle(running: tuple[ArmsRig, Viewer, Context]) -> None:
    _, viewer, _ = running
    drawing = viewer._robots["/left"].drawing
    assert viewer.grid.visible and not viewer.world_axes.visible
    assert not any(frame.show_axes for frame in drawing.links.values())
    viewer.axes_box.value = True  # as a click in the page sets it
    viewer.grid_box.value = False
    assert viewer.world_axes.visible and not viewer.grid.visible
    assert all(frame.show_axes for frame in drawing.links.values())
