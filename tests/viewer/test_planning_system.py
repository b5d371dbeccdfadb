"""The viewer's planning panels on the running MoveIt example (both launches, started once).

The tests drive each arm's panel through the handlers its buttons call: a named state planned
(a preview, no motion) and executed (the arm's joint states reach it), the goal marker dragged
to a reachable pose (an IK solution shown) and to an unreachable one (shown red), a box added
to and removed from the arm's planning scene. The last test clicks the page itself in chromium:
Plan draws the blue preview ghost, Plan & Execute takes the arm to the state.
"""

from __future__ import annotations

import socket
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ar4sim.graph import Context
from ar4sim.viewer.app import Viewer, ViewerOptions
from ar4sim.viewer.arm_panel import ArmPanel
from ar4sim.viewer.planning_panel import PlanningPanel
from nodes.moveit_rig import JOINTS, GraphPeer, moveit_system

pytestmark = pytest.mark.timeout(240)

UPRIGHT = {"joint_1": 0.0, "joint_2": -0.087, "joint_3": -1.4, "joint_4": 0.0, "joint_5": 0.0,
           "joint_6": 0.0}
HOME = dict.fromkeys(JOINTS, 0.0)
# A pose the arm reaches clear of itself, the floor and the other arm (its tip, by FK).
REACHABLE = {"joint_1": 0.3, "joint_2": 0.25, "joint_3": -0.7, "joint_4": 0.1, "joint_5": 0.6,
             "joint_6": 0.0}


@dataclass
class Rig:
    viewer: Viewer
    peer: GraphPeer
    env: dict[str, str]
    moveit: Any


def _until(condition: Callable[[], Any], timeout_s: float,
           what: str | Callable[[], str]) -> Any:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.05)
    said = what() if callable(what) else what
    raise AssertionError(f"{said} within {timeout_s} s")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@pytest.fixture(scope="module")
def rig() -> Iterator[Rig]:
    with moveit_system() as (system, moveit):
        env = system.env
        context = Context(int(env["ROS_DOMAIN_ID"]), router_endpoint=env["AR4SIM_ROUTER"])
        # The camera close to the left arm, whose preview ghost the page test looks for, from
        # its side: the arm reaches forward (-y) at home, which a front view would foreshorten.
        viewer = Viewer(context, ViewerOptions(port=_free_port(), rate_hz=30.0,
                                               camera_position=(-1.6, -0.6, 0.7),
                                               camera_look_at=(-0.5, -0.1, 0.35)))
        peer = GraphPeer(env, "planning_panel_test")
        peer.spin()
        try:
            for namespace in ("/left", "/right"):
                panel = _until(partial(_planning, viewer, namespace), 30.0,
                               f"no planning panel for {namespace}")
                _until(partial(_has_state, panel, "upright"), 15.0,
                       f"the SRDF's named states never reached {namespace}'s panel")
            yield Rig(viewer, peer, env, moveit)
        finally:
            peer.close()
            viewer.close()
            context.close()


def _has_state(panel: PlanningPanel, label: str) -> bool:
    return label in panel.states.labels()


def _arm(viewer: Viewer, namespace: str) -> ArmPanel:
    return viewer.panel(namespace)


def _planning(viewer: Viewer, namespace: str) -> PlanningPanel | None:
    try:
        return viewer.panel(namespace).planning
    except Exception:  # noqa: BLE001 - not drawn yet
        return None


def _panel(rig: Rig, namespace: str) -> PlanningPanel:
    panel = _planning(rig.viewer, namespace)
    assert panel is not None
    return panel


def _joints(rig: Rig, namespace: str) -> dict[str, float]:
    feed = rig.viewer.feed.robot(namespace)
    assert feed is not None
    return {j: feed.joint_positions[j] for j in JOINTS if j in feed.joint_positions}


def _near(q: dict[str, float], goal: dict[str, float], tol: float) -> bool:
    return all(abs(q.get(j, np.inf) - v) <= tol for j, v in goal.items())


def _settled(rig: Rig, namespace: str) -> dict[str, float]:
    """Return the arm's joints once two reads 0.3 s apart agree (it stands still)."""
    last: dict[str, float] = {}

    def still() -> dict[str, float] | None:
        nonlocal last
        now = _joints(rig, namespace)
        steady = len(now) == 6 and _near(now, last, 1e-3)
        last = now
        return now if steady else None

    def after_a_while() -> dict[str, float] | None:
        time.sleep(0.3)
        return still()

    result: dict[str, float] = _until(after_a_while, 20.0, f"{namespace} never stood still")
    return result


@pytest.mark.parametrize("namespace", ["/left", "/right"])
def test_a_named_state_is_planned_previewed_then_executed(rig: Rig, namespace: str) -> None:
    panel = _panel(rig, namespace)
    assert panel.planner_dropdown.options[0] == "(group default)"
    before = _settled(rig, namespace)
    assert not _near(before, UPRIGHT, 0.05), "the arm already stands upright: nothing to show"
    panel.pick_named("upright")
    assert panel.goal is not None and panel.goal.positions == UPRIGHT
    panel.plan()
    _until(lambda: panel.status.startswith("plan: SUCCESS"), 60.0,
           f"Plan answered no SUCCESS (status: {panel.status!r})")
    assert "planned in" in panel.status and "trajectory" in panel.status
    preview = panel.preview
    assert preview is not None and preview.duration_s > 0.2
    assert _near(preview.end(), UPRIGHT, 1e-3)
    assert _near(preview.at(0.0), before, 0.01)
    _until(lambda: panel.preview_ghost.visible, 5.0, "the preview ghost was never shown")
    # One ghost at the goal: the preview ends there, so the goal ghost stands aside.
    assert not panel.goal_ghost.visible
    # Plan only: the arm stayed where it was.
    time.sleep(0.5)
    assert _near(_joints(rig, namespace), before, 0.01)
    other = "/right" if namespace == "/left" else "/left"
    other_before = _joints(rig, other)

    panel.execute()
    _until(lambda: panel.status.startswith("execute:") and not panel.running, 60.0,
           "Execute never ended")
    assert panel.status.startswith("execute: SUCCESS"), panel.status
    _until(lambda: _near(_joints(rig, namespace), UPRIGHT, 0.01), 10.0,
           f"{namespace}'s joint states never reached upright: {_joints(rig, namespace)}")
    assert _near(_joints(rig, other), other_before, 0.01), "the other arm moved too"
    # Executed: the arm shows where the plan ended; the preview goes.
    _until(lambda: not panel.preview_ghost.visible, 5.0, "the preview stayed after Execute")
    _until(lambda: panel.goal_ghost.visible, 5.0, "the goal ghost did not come back")


@pytest.mark.parametrize("namespace", ["/left", "/right"])
def test_the_dragged_marker_shows_its_ik_solution_or_that_it_has_none(
        rig: Rig, namespace: str) -> None:
    arm, panel = _arm(rig.viewer, namespace), _panel(rig, namespace)
    _until(lambda: panel.T_world_root is not None, 5.0, "the arm was never placed")
    T_world_root = panel.T_world_root
    assert T_world_root is not None
    T_root_tip = panel.tree.link_pose("ee_link", REACHABLE)
    target = T_world_root @ T_root_tip
    sent = panel.ik_requests
    arm.move_goal_marker(target)
    _until(lambda: panel.goal_status == "reachable", 20.0,
           lambda: f"the reachable pose was not shown reachable ({panel.goal_md.content}, "
           f"{panel.ik_requests} IK requests)")
    assert panel.ik_requests > sent
    goal = panel.goal
    assert goal is not None and goal.source == "marker"
    # The solution puts the tip where the marker is (not necessarily the same joints).
    solved = T_world_root @ panel.tree.link_pose("ee_link", goal.positions)
    assert np.allclose(solved[:3, 3], target[:3, 3], atol=2e-3)
    _until(lambda: panel.goal_ghost.visible and panel.goal_ball.visible, 5.0,
           "no goal ghost and ball were shown")
    assert tuple(panel.goal_ball.color) == (20, 200, 60)

    far = target.copy()
    far[:3, 3] += (0.0, 0.0, 3.0)  # 3 m above: out of the arm's reach
    arm.move_goal_marker(far)
    _until(lambda: panel.goal_status == "unreachable", 20.0,
           lambda: f"the pose 3 m up was not shown unreachable ({panel.goal_md.content})")
    assert "unreachable" in panel.goal_md.content
    assert panel.goal is None
    _until(lambda: tuple(panel.goal_ball.color) == (230, 20, 20), 5.0, "the ball never went red")
    assert not panel.goal_ghost.visible
    panel.plan()
    assert panel.status.startswith("plan: no goal")


@pytest.mark.parametrize("namespace", ["/left", "/right"])
def test_a_box_added_here_is_in_the_scene_and_drawn_then_removed(
        rig: Rig, namespace: str) -> None:
    panel = _panel(rig, namespace)
    panel.box_size.value = (0.05, 0.06, 0.07)
    panel.box_position.value = (0.1, -0.4, 0.05)
    panel.add_box()
    _until(lambda: panel.added_boxes, 15.0, f"the box was not added ({panel.status})")
    box_id = panel.added_boxes[-1]
    scene = rig.peer.call("moveit_msgs/srv/GetPlanningScene", f"{namespace}/get_planning_scene",
                          components=rig.peer.store.new("moveit_msgs/msg/PlanningSceneComponents",
                                                        components=16)).scene
    objects = {str(o.id): o for o in scene.world.collision_objects}
    assert box_id in objects
    box = objects[box_id]
    assert list(box.primitives[0].dimensions) == pytest.approx([0.05, 0.06, 0.07])
    assert (box.pose.position.x, box.pose.position.y, box.pose.position.z) == \
        pytest.approx((0.1, -0.4, 0.05))
    # The panel drew it, under the arm's frame, and lists it.
    _until(lambda: box_id in panel._drawn_objects, 10.0, "the box was never drawn")
    assert box_id in panel.objects_md.content
    other = _panel(rig, "/right" if namespace == "/left" else "/left")
    assert box_id not in {o.object_id for o in other.objects}

    panel.remove_boxes()
    _until(lambda: not panel.added_boxes, 15.0, f"the box was not removed ({panel.status})")
    _until(lambda: box_id not in panel._drawn_objects, 10.0, "the box stayed drawn")
    scene = rig.peer.call("moveit_msgs/srv/GetPlanningScene", f"{namespace}/get_planning_scene",
                          components=rig.peer.store.new("moveit_msgs/msg/PlanningSceneComponents",
                                                        components=16)).scene
    assert box_id not in {str(o.id) for o in scene.world.collision_objects}


def test_stop_cancels_a_running_plan_and_execute(rig: Rig) -> None:
    panel = _panel(rig, "/right")
    start = _settled(rig, "/right")
    name, target = ("upright", UPRIGHT) if _near(start, HOME, 0.05) else ("home", HOME)
    panel.pick_named(name)
    panel.plan_and_execute()
    _until(lambda: not _near(_joints(rig, "/right"), start, 0.05), 30.0,
           lambda: f"the right arm never started moving ({panel.status})")
    panel.stop()
    assert panel.status.startswith("stop: cancel asked of /right/move_action")
    _until(lambda: not panel.running, 20.0, "the cancelled goal never ended")
    assert "PREEMPTED" in panel.status, panel.status
    stopped = _settled(rig, "/right")
    assert not _near(stopped, target, 0.01), "the arm went all the way despite Stop"
    panel.stop()
    assert panel.status == "stop: nothing is running"


def test_a_gripper_state_is_planned_and_executed_by_move_group(rig: Rig) -> None:
    panel = _panel(rig, "/left")
    panel.pick_named("ar_gripper: open")

    def jaw() -> float:
        feed = rig.viewer.feed.robot("/left")
        assert feed is not None
        return feed.joint_positions.get("gripper_jaw1_joint", -1.0)

    panel.plan()
    _until(lambda: panel.status.startswith("plan: SUCCESS"), 30.0,
           lambda: panel.status)
    assert abs(jaw()) < 1e-3  # a plan alone moves nothing
    panel.plan_and_execute()
    _until(lambda: panel.status.startswith("plan & execute: SUCCESS"), 30.0,
           lambda: panel.status)
    # The gripper controller answers once within its goal tolerance; the jaws go on to 0.014.
    _until(lambda: abs(jaw() - 0.014) < 1e-3, 30.0, lambda: f"the jaws never opened: {jaw()}")
    panel.pick_named("ar_gripper: closed")
    panel.plan()
    _until(lambda: panel.status.startswith("plan: SUCCESS"), 30.0,
           lambda: panel.status)
    panel.execute()
    _until(lambda: abs(jaw()) < 1e-3, 30.0, lambda: f"the jaws never closed: {jaw()}")


# -- in the page ----------------------------------------------------------------------------------

# The centre of the first element after the folder header `arm <label>` (and before the next
# arm's) that `match(element)` picks, scrolled into view; null where there is none.
FIND_IN_ARM = """
((label, kind, text) => {
  const match = (e) => kind === 'button'
    ? e.tagName === 'BUTTON' && e.innerText.trim() === text
    : e.tagName === 'INPUT' && e.__afterLabel === true;
  const walker = document.createTreeWalker(document.body,
                                           NodeFilter.SHOW_ELEMENT | NodeFilter.SHOW_TEXT);
  let arm = null, labelSeen = false;
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    if (n.nodeType === 3) {
      const t = n.data.trim();
      const m = /^arm (\\S+)$/.exec(t);
      if (m) { arm = m[1]; labelSeen = false; }
      if (arm === label && kind === 'input' && t === text) labelSeen = true;
      continue;
    }
    if (arm !== label) continue;
    if (kind === 'input' && n.tagName === 'INPUT' && labelSeen) n.__afterLabel = true;
    if (match(n)) {
      n.scrollIntoView({block: 'center'});
      const r = n.getBoundingClientRect();
      return {x: r.x + r.width / 2, y: r.y + r.height / 2};
    }
  }
  return null;
})(%r, %r, %r)
"""
# The centre of the open dropdown's option reading `text`.
OPTION = """
((text) => {
  const o = [...document.querySelectorAll('[role="option"]')]
    .find(e => e.innerText.trim() === text);
  if (!o) return null;
  o.scrollIntoView({block: 'center'});
  const r = o.getBoundingClientRect();
  return {x: r.x + r.width / 2, y: r.y + r.height / 2};
})(%r)
"""


def _blue_pixels(picture: np.ndarray) -> int:
    """Return how many pixels of the 3D view (left of the panel) are the preview ghost's blue.

    The ghost, (38, 102, 255) at 45 % over the lit scene, shows as a dull blue such as
    (120, 116, 155); no arm, grid or background pixel has blue so far above red and green.
    """
    view = picture[:, : int(picture.shape[1] * 0.66), :3].astype(int)
    r, g, b = view[..., 0], view[..., 1], view[..., 2]
    return int(((b > 120) & (b - np.maximum(r, g) > 25)).sum())


def _blue_now(browser: Any) -> int:
    """Return the blue pixels of a screenshot; -1 where a loaded machine gave none in time."""
    try:
        return _blue_pixels(browser.screenshot())
    except TimeoutError:
        return -1


def _steady_blue(browser: Any) -> int:
    """Return the blue pixels once two screenshots a second apart agree (the page drew)."""
    last = -1

    def steady() -> list[int] | None:
        nonlocal last
        time.sleep(1.0)
        now = _blue_now(browser)
        agreed = now >= 0 and abs(now - last) < 30
        last = now
        return [now] if agreed else None

    result: list[int] = _until(steady, 90.0, "the page never stood still")
    return result[0]


def _keep(browser: Any, path: Path) -> Path:
    """Save the page's picture for a failure message; return where."""
    from PIL import Image

    Image.fromarray(browser.screenshot()).save(path)
    return path


def _page(browser: Any, expression: str, timeout_s: float = 60.0) -> Any:
    """Return the value of `expression` once truthy; a slow answer (a loaded machine) is
    waited out rather than taken as a failure."""

    def value() -> Any:
        try:
            return browser.evaluate(expression)
        except TimeoutError:
            return None

    return _until(value, timeout_s, f"the page never made true: {expression[:80]}")


def _click(browser: Any, where: dict[str, float]) -> None:
    """Click at `where`, waiting out a browser too loaded to answer within its 30 s."""
    for _ in range(4):
        try:
            browser.click(where["x"], where["y"])
            return
        except TimeoutError:
            continue
    raise AssertionError("the browser never took the click")


def _click_in_arm(browser: Any, label: str, kind: str, text: str) -> None:
    _page(browser, FIND_IN_ARM % (label, kind, text))
    # The panel scrolled to it: read the place again once it stands still.
    where = _page(browser, FIND_IN_ARM % (label, kind, text))
    _click(browser, where)


@pytest.mark.browser
@pytest.mark.timeout(480)  # a loaded machine slows chromium's software WebGL most of all
def test_in_the_page_plan_draws_the_ghost_and_plan_and_execute_moves_the_arm(
        rig: Rig, tmp_path: Path) -> None:
    from .browser import Browser, ensure_chromium

    panel = _panel(rig, "/left")
    start = _settled(rig, "/left")
    # Somewhere the arm is not: the plan then has a path for the ghost to play.
    name, target = ("upright", UPRIGHT) if _near(start, HOME, 0.05) else ("home", HOME)
    browser = Browser(ensure_chromium())
    try:
        for attempt in range(3):  # a starved browser may miss the 30 s load event
            try:
                browser.open(rig.viewer.url)
                break
            except (RuntimeError, TimeoutError):
                if attempt == 2:
                    raise
        _page(browser, "document.body.innerText.includes('Plan & Execute')", 90.0)
        # The scene drawn (a cold browser compiles its shaders first); no preview: the last
        # plan of this arm was executed.
        _until(lambda: not panel.preview_ghost.visible, 5.0, "an executed plan still shows")
        before = _steady_blue(browser)

        _click_in_arm(browser, "left", "input", "named state")
        _click(browser, _page(browser, OPTION % name))
        _until(lambda: panel.goal is not None and panel.goal.source == f"named {name}", 15.0,
               lambda: f"picking {name!r} in the page set no goal ({panel.goal})")

        _click_in_arm(browser, "left", "button", "Plan")
        _until(lambda: panel.status.startswith("plan: SUCCESS"), 60.0,
               lambda: f"Plan in the page gave no plan ({panel.status}); the launch printed:\n"
               + rig.moveit.output()[-3000:])
        _page(browser, "document.body.innerText.includes('plan: SUCCESS')")
        # The ghost plays the plan in blue: the picture holds it (viser fades it in).
        _until(lambda: _blue_now(browser) > before + 1500, 60.0,
               lambda: f"no blue preview ghost appeared after Plan ({before} blue pixels "
               f"before); the page is in {_keep(browser, tmp_path / 'after_plan.png')}")
        assert _near(_joints(rig, "/left"), start, 0.01), "Plan moved the arm"

        _click_in_arm(browser, "left", "button", "Plan & Execute")
        _until(lambda: panel.status.startswith("plan & execute:") and not panel.running, 60.0,
               lambda: f"Plan & Execute never ended ({panel.status})")
        assert panel.status.startswith("plan & execute: SUCCESS"), panel.status
        _until(lambda: _near(_joints(rig, "/left"), target, 0.01), 15.0,
               lambda: f"the left arm never reached {name}: {_joints(rig, '/left')}")
    finally:
        browser.close()


# Last: the path it publishes keeps playing on the left arm's page.
def test_a_path_published_on_display_planned_path_is_previewed(rig: Rig) -> None:
    from ar4sim.msgs.yaml import fill_message

    panel = _panel(rig, "/left")
    store = rig.peer.store
    points = [{"positions": [0.0] * 6, "time_from_start": {"sec": 0}},
              {"positions": [0.4, 0.0, 0.0, 0.0, 0.0, 0.0],
               "time_from_start": {"sec": 1, "nanosec": 250_000_000}}]
    display = fill_message(store, "moveit_msgs/msg/DisplayTrajectory", {
        "trajectory": [{"joint_trajectory": {"joint_names": JOINTS, "points": points}}]})
    publisher = rig.peer.node.create_publisher("moveit_msgs/msg/DisplayTrajectory",
                                               "/left/display_planned_path", 10)
    try:
        def shown() -> bool:
            publisher.publish(display)  # again until heard: the subscription may be matching
            preview = panel.preview
            return preview is not None and preview.duration_s == pytest.approx(1.25)

        _until(shown, 15.0, "the published path was never previewed")
        preview = panel.preview
        assert preview is not None and preview.at(0.625)["joint_1"] == pytest.approx(0.2)
        _until(lambda: panel.preview_ghost.visible, 5.0, "no preview ghost")
        right = _panel(rig, "/right").preview
        assert right is None or right.duration_s != pytest.approx(1.25)
    finally:
        rig.peer.node.destroy_publisher(publisher)
