"""The viewer's plots: a controller's history (window, thinning, restarts) and the charts the
viewer sends for each arm whose trajectory controller publishes its controller_state."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from ar4sim.graph import Context, Node
from ar4sim.viewer.app import Viewer, ViewerOptions
from ar4sim.viewer.errors import ViewerError
from ar4sim.viewer.plot_panel import CONTROLLER_STATE_TYPE, JointHistory, Sample
from system.rig import wait_until

pytestmark = pytest.mark.timeout(60)

JOINTS = ("joint_1", "joint_2", "joint_3")


def _sample(t_s: float, k: float = 1.0) -> Sample:
    reference = (0.1 * k, 0.2 * k, 0.3 * k)
    feedback = (0.1 * k - 0.01, 0.2 * k, 0.3 * k + 0.02)
    return Sample(t_s, reference, feedback, tuple(r - f for r, f in zip(reference, feedback,
                                                                          strict=True)))


def test_history_keeps_the_window_and_thins_to_the_chart_size() -> None:
    history = JointHistory(window_s=2.0, max_points=50)
    for k in range(500):  # 5 s at 100 Hz
        history.add(JOINTS, _sample(10.0 + k * 0.01, k))
    window = history.window("joint_2")
    assert window is not None
    assert len(window.t_s) <= 50
    assert window.t_s[-1] == 0.0  # the newest sample is always drawn
    assert window.t_s[0] >= -2.0 - 1e-9
    assert window.commanded[-1] == pytest.approx(0.2 * 499)
    assert window.measured[-1] == pytest.approx(0.2 * 499)
    assert window.errors.shape == (3, len(window.t_s))
    assert window.errors[0, -1] == pytest.approx(0.01)
    assert window.errors[2, -1] == pytest.approx(-0.02)


def test_history_restarts_when_time_goes_back_or_joints_change() -> None:
    history = JointHistory(window_s=5.0)
    assert history.window("joint_1") is None
    for t in (1.0, 1.1, 1.2):
        history.add(JOINTS, _sample(t))
    history.add(JOINTS, _sample(0.05))  # the world was reset
    window = history.window("joint_1")
    assert window is not None and list(window.t_s) == [0.0]
    history.add(("a", "b"), Sample(0.1, (1.0, 2.0), (1.0, 2.0), (0.0, 0.0)))
    assert history.joint_names == ("a", "b")
    with pytest.raises(ViewerError, match="no joint 'joint_1' in the controller's state; "
                                          "joints: a, b"):
        history.window("joint_1")


@pytest.mark.parametrize(("window_s", "max_points", "complaint"), [
    (0.0, 10, "plot window must be > 0 s, got 0.0"),
    (float("nan"), 10, "plot window must be > 0 s, got nan"),
    (1.0, 1, "a chart needs at least 2 points, got max_points=1"),
])
def test_history_refuses_bad_settings(window_s: float, max_points: int, complaint: str) -> None:
    with pytest.raises(ViewerError, match=complaint):
        JointHistory(window_s=window_s, max_points=max_points)


@pytest.fixture(scope="module")
def viewer_and_arm() -> Iterator[tuple[Viewer, Node, Any]]:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    context = Context()
    controller = Node(context, "joint_trajectory_controller", namespace="/left")
    publisher = controller.create_publisher(CONTROLLER_STATE_TYPE, "~/controller_state", 10)
    viewer = Viewer(context, ViewerOptions(port=port))
    try:
        yield viewer, controller, publisher
    finally:
        viewer.close()
        controller.destroy_node()
        context.close()


def _state(node: Node, t_s: float, reference: list[float], feedback: list[float]) -> Any:
    msg = node.context.store.new(CONTROLLER_STATE_TYPE, joint_names=list(JOINTS))
    msg.header.stamp.sec, msg.header.stamp.nanosec = int(t_s), round(t_s % 1.0 * 1e9)
    msg.reference.positions = np.array(reference)
    msg.feedback.positions = np.array(feedback)
    msg.error.positions = np.array(reference) - np.array(feedback)
    return msg


def test_viewer_charts_commanded_against_measured_per_arm(
    viewer_and_arm: tuple[Viewer, Node, Any]
) -> None:
    viewer, controller, publisher = viewer_and_arm
    plots = viewer.plots
    # The viewer's own timer finds the arm by its controller_state topic.
    arm = wait_until(lambda: plots.arms.get("/left"), 5.0, "the viewer's plots of /left")
    assert arm.topic == "/left/joint_trajectory_controller/controller_state"
    with pytest.raises(ViewerError, match="no plots for '/right'; plotted: /left"):
        plots.arm("/right")
    for k in range(20):
        q = 0.05 * k
        publisher.publish(_state(controller, 3.0 + 0.01 * k, [q, 2 * q, -q],
                                 [q - 0.01, 2 * q, -q + 0.03]))
    wait_until(lambda: arm.history.version >= 20, 5.0, "the 20 states in the plot history")
    plots.tick(watched_only=False)  # as the timer does while a page is open
    assert arm.charts is not None
    commanded, errors = arm.charts
    assert tuple(arm.joint.options) == JOINTS and arm.joint.value == "joint_1"
    t_s, reference, measured = commanded.data
    assert t_s[0] == pytest.approx(-0.19) and t_s[-1] == 0.0
    assert reference[-1] == pytest.approx(0.95) and measured[-1] == pytest.approx(0.94)
    assert [s["label"] for s in commanded.series] == ["t (s)", "commanded", "measured"]
    assert [s["label"] for s in errors.series] == ["t (s)", *JOINTS]
    assert errors.data[1][-1] == pytest.approx(0.01)
    assert errors.data[3][-1] == pytest.approx(-0.03)

    arm.joint.value = "joint_2"  # the page's chooser
    sends = plots.sends
    plots.tick(watched_only=False)
    assert plots.sends == sends + 1
    assert commanded.data[1][-1] == pytest.approx(1.9)
    plots.tick(watched_only=False)
    assert plots.sends == sends + 1  # nothing new: nothing sent
    assert all(math.isfinite(v) for v in commanded.data[2])
