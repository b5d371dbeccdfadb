"""The viewer's teleop panel: its logic (jogs → twist, holds, the stream's pace, status names),
the page's keys and buttons reaching it in chromium, and a jog moving a real arm through its
servo_node on the dual-arm world with joystick_servo.launch.py."""

from __future__ import annotations

import html
import math
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ar4sim.viewer.errors import ViewerError
from ar4sim.viewer.teleop import (
    HOLD_TIMEOUT_S,
    JOG_NAMES,
    MAX_ANGULAR_RAD_S,
    MAX_LINEAR_M_S,
    HeldJogs,
    JogStream,
    KeyboardSeat,
    Twist,
    jog,
    live_namespace,
    status_name,
    twist_of,
)
from ar4sim.viewer.teleop_panel import PAD_MARK, keyboard_script

pytestmark = pytest.mark.timeout(180)

JOINTS = [f"joint_{i}" for i in range(1, 7)]
READY = [0.0, 0.3, -0.5, 0.0, 0.8, 0.0]  # out of the singular home pose


def _until(condition: Callable[[], Any], timeout_s: float,
           what: str | Callable[[], str]) -> Any:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"{what() if callable(what) else what} within {timeout_s} s")


# -- jogs and the twist they make -----------------------------------------------------------------

def test_each_axis_has_a_jog_both_ways_and_an_unknown_one_is_named() -> None:
    assert JOG_NAMES == ("+x", "-x", "+y", "-y", "+z", "-z", "+roll", "-roll", "+pitch",
                         "-pitch", "+yaw", "-yaw")
    assert jog("+pitch").component == 4 and jog("+pitch").angular
    assert jog("-x").sign == -1.0 and not jog("-x").angular
    with pytest.raises(ViewerError, match=r"no jog 'x'; valid: \+x, -x, \+y"):
        jog("x")


def test_a_held_jog_moves_at_the_speed_and_opposites_cancel() -> None:
    assert twist_of(["+z"], 0.05, 0.3) == Twist((0.0, 0.0, 0.05), (0.0, 0.0, 0.0))
    assert twist_of(["-yaw"], 0.05, 0.3) == Twist((0.0, 0.0, 0.0), (0.0, 0.0, -0.3))
    assert twist_of(["+x", "-x"], 0.05, 0.3).zero
    assert twist_of([], 0.05, 0.3).zero
    # Two directions share the speed: the tip never moves faster than the slider says.
    diagonal = twist_of(["+x", "-y", "+roll"], 0.04, 0.2)
    assert diagonal.linear == pytest.approx((0.04 / math.sqrt(2), -0.04 / math.sqrt(2), 0.0))
    assert diagonal.angular == pytest.approx((0.2, 0.0, 0.0))
    assert math.hypot(*diagonal.linear) == pytest.approx(0.04)


@pytest.mark.parametrize(("linear", "angular", "message"), [
    (0.0, 0.3, r"linear speed 0.0 m/s is not in \(0, 0.4\]"),
    (0.5, 0.3, r"linear speed 0.5 m/s is not in \(0, 0.4\]"),
    (0.05, 0.9, r"angular speed 0.9 rad/s is not in \(0, 0.8\]"),
    (0.05, float("nan"), r"angular speed nan rad/s"),
])
def test_speeds_beyond_servos_caps_are_refused(linear: float, angular: float,
                                               message: str) -> None:
    with pytest.raises(ViewerError, match=message):
        twist_of(["+x"], linear, angular)
    assert twist_of(["+x"], MAX_LINEAR_M_S, MAX_ANGULAR_RAD_S).linear == (0.4, 0.0, 0.0)


def test_status_codes_have_their_servo_names() -> None:
    assert status_name(0) == "NO_WARNING"
    assert status_name(1) == "DECELERATE_FOR_APPROACHING_SINGULARITY"
    assert status_name(2) == "HALT_FOR_SINGULARITY"
    assert status_name(-1) == "INVALID"
    assert status_name(6) == "JOINT_BOUND"
    assert status_name(42) == "unknown status code 42"


# -- holds ----------------------------------------------------------------------------------------

def test_a_jog_is_held_while_its_repeats_come_and_released_after_they_stop() -> None:
    holds = HeldJogs(timeout_s=0.3)
    assert holds.hold("+x", "page 1", 10.0)
    assert holds.hold("+z", "page 2", 10.1)
    assert holds.held(10.2) == {"+x", "+z"}
    assert holds.hold("+x", "page 1", 10.25)
    assert holds.held(10.5) == {"+x"}  # +z was not repeated for 0.4 s: let go
    assert holds.held(10.6) == set()
    holds.hold("+y", "page 1", 11.0)
    holds.release("+y", "page 1")
    assert holds.held(11.0) == set()
    holds.hold("-y", "page 3", 12.0)
    holds.drop_source("page 3")  # the page closed
    assert holds.held(12.0) == set()
    with pytest.raises(ViewerError, match="no jog 'up'"):
        holds.hold("up", "page 1", 12.0)
    with pytest.raises(ViewerError, match="hold timeout 0 s is not > 0"):
        HeldJogs(timeout_s=0)


def test_stop_ignores_a_button_still_pressed_until_it_is_let_go() -> None:
    holds = HeldJogs(timeout_s=0.3)
    holds.hold("+x", "page", 0.0)
    holds.stop_all(0.1)
    assert holds.held(0.1) == set()
    # The page still reports the button held: it moves nothing.
    for t in (0.15, 0.3, 0.45, 0.6):
        assert not holds.hold("+x", "page", t)
        assert holds.held(t) == set()
    # Let go (no repeat for longer than the timeout), pressed again: it counts.
    assert holds.hold("+x", "page", 1.0)
    assert holds.held(1.0) == {"+x"}


# -- the stream -----------------------------------------------------------------------------------

def test_the_stream_sends_at_its_period_and_one_zero_twist_on_release() -> None:
    stream = JogStream(period_s=0.05)
    assert stream.step([], 0.04, 0.3, 0.0) is None  # nothing held, nothing moving: silence
    first = stream.step(["+y"], 0.04, 0.3, 1.0)
    assert first == Twist((0.0, 0.04, 0.0))
    assert stream.step(["+y"], 0.04, 0.3, 1.02) is None  # not due yet
    assert stream.step(["+y"], 0.04, 0.3, 1.05) == first
    sent = sum(stream.step(["+y"], 0.04, 0.3, 1.05 + i * 0.01) is not None for i in range(1, 101))
    assert sent == 20  # one second of a 100 Hz caller: 20 twists
    stop = stream.step([], 0.04, 0.3, 2.1)
    assert stop is not None and stop.zero and not stream.moving
    assert stream.step([], 0.04, 0.3, 2.2) is None
    stream.step(["+z"], 0.04, 0.3, 3.0)
    stream.reset()  # servo paused: no zero twist owed
    assert stream.step([], 0.04, 0.3, 3.1) is None
    with pytest.raises(ViewerError, match="at least 10 times a second"):
        JogStream(period_s=0.2)


def test_a_timers_jitter_loses_no_twist_and_a_clock_reset_stalls_nothing() -> None:
    stream = JogStream(period_s=0.05)
    ticks = [10.0 + 0.05 * i + (0.003 if i % 2 else -0.003) for i in range(40)]
    assert all(stream.step(["+x"], 0.04, 0.3, t) is not None for t in ticks)
    # A slow tick (0.3 s late): sent at once, then every period from there, not a burst.
    late = ticks[-1] + 0.35
    assert stream.step(["+x"], 0.04, 0.3, late) is not None
    assert stream.step(["+x"], 0.04, 0.3, late + 0.01) is None
    assert stream.step(["+x"], 0.04, 0.3, late + 0.05) is not None
    # The world restarts and its clock with it: the stream goes on at once.
    assert stream.step(["+x"], 0.04, 0.3, 0.5) is not None
    assert stream.step(["+x"], 0.04, 0.3, 0.55) is not None


def test_the_keyboard_goes_to_one_arm_at_a_time() -> None:
    seat, left, right = KeyboardSeat(), object(), object()
    assert seat.take(left) is None and seat.owner is left
    assert seat.take(left) is None
    assert seat.take(right) is left and seat.owner is right
    seat.leave(left)
    assert seat.owner is right
    seat.leave(right)
    assert seat.owner is None


def test_the_live_arm_names_a_namespace() -> None:
    assert live_namespace("left") == "/left"
    assert live_namespace("/right") == "/right"
    assert live_namespace("") == ""


def test_the_keyboard_script_is_one_escaped_attribute_naming_the_buttons() -> None:
    content = keyboard_script("left", {"KeyW": "abc-1", "KeyS": "abc-2"})
    assert content.startswith("<img ") and content.count('"') == 8  # four attributes, quoted
    source = html.unescape(content.split('onerror="', 1)[1].rsplit('"', 1)[0])
    assert '{"KeyW": "abc-1", "KeyS": "abc-2"}' in source
    assert "if(true)" in source and 'var arm="left"' in source
    assert "if(false)" in keyboard_script("left", None)


# -- on a page in chromium (stand-in arms, no servo) ----------------------------------------------

@dataclass
class Page:
    viewer: Any
    browser: Any
    panel: Any


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Page]:
    import socket

    from ar4sim.graph import Context
    from ar4sim.viewer.app import Viewer, ViewerOptions

    from .arms_rig import ArmsRig
    from .browser import Browser, ensure_chromium

    binary = ensure_chromium()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    context = Context()
    rig = ArmsRig(context, Path(tmp_path_factory.mktemp("rig")))
    viewer = Viewer(context, ViewerOptions(port=port))
    browser = None
    try:
        _until(lambda: sorted(viewer.robot_labels()) == ["left", "right"], 20.0,
               "the two arms were not drawn")
        arm = viewer.panel("/left")
        # No servo_node here: the folder is attached by hand, as the viewer does once it finds
        # one; holds reach it all the same (no twist goes out without servo's TWIST mode).
        assert arm.teleop is None and "no servo_node is running for /left" in \
            arm.teleop_md.content
        panel = arm.attach_teleop(viewer.node, viewer.keyboard)
        browser = Browser(binary)
        browser.open(viewer.url)
        yield Page(viewer, browser, panel)
    finally:
        if browser is not None:
            browser.close()
        viewer.close()
        rig.close()
        context.close()


def _button_centre(page: Page, name: str) -> tuple[float, float]:
    """Return the centre of a jog button, once nothing covers it there."""
    uuid = page.panel.buttons[name]._impl.uuid
    box = page.browser.wait_for(
        f"(function(){{var b=document.getElementById('{uuid}');if(!b)return null;"
        "b.scrollIntoView({block:'center'});var r=b.getBoundingClientRect();"
        "var x=r.x+r.width/2,y=r.y+r.height/2,hit=document.elementFromPoint(x,y);"
        "return hit&&b.contains(hit)?[x,y]:null;})()", 30.0)
    return float(box[0]), float(box[1])


def _key(page: Page, kind: str, code: str) -> None:
    page.browser.send("Input.dispatchKeyEvent", type=kind, code=code, key=code[-1].lower(),
                      windowsVirtualKeyCode=ord(code[-1]))


def _repeats(panel: Any, held: set[str], at_least: int, timeout_s: float) -> None:
    """Wait until `held` is held and the page has repeated it `at_least` more times."""
    _until(lambda: panel.held_jogs() == held, timeout_s,
           lambda: f"{set(panel.held_jogs()) or 'nothing'} held, not {held}")
    heard = panel.holds_heard
    _until(lambda: panel.holds_heard >= heard + at_least, timeout_s,
           f"the page did not repeat the hold of {held}")


def _let_go(panel: Any, held: set[str]) -> None:
    """Wait until exactly `held` is held (with nothing: until the page stops repeating)."""
    _until(lambda: panel.held_jogs() == held, 20.0,
           lambda: f"{set(panel.held_jogs())} still held, not {held or 'nothing'}")
    if held:
        return
    # A repeat sent before the release may come late; then none comes at all.
    def quiet() -> bool:
        heard = panel.holds_heard
        time.sleep(1.0)
        return panel.holds_heard == heard and not panel.held_jogs()

    _until(quiet, 20.0, "the page went on repeating a released hold")
    assert not panel.held_jogs()


# The page renders the arms with software WebGL on a shared machine, where its timers may run
# late: the tests wait for repeats to come rather than for them to come on time.

@pytest.mark.browser
def test_a_pressed_button_holds_its_jog_until_released(page: Page) -> None:
    browser = page.browser
    x, y = _button_centre(page, "+z")
    browser.send("Input.dispatchMouseEvent", type="mouseMoved", x=x, y=y)
    browser.send("Input.dispatchMouseEvent", type="mousePressed", x=x, y=y, button="left",
                 clickCount=1)
    try:
        _repeats(page.panel, {"+z"}, 3, 20.0)
    finally:
        browser.send("Input.dispatchMouseEvent", type="mouseReleased", x=x, y=y, button="left",
                     clickCount=1)
    _let_go(page.panel, set())


@pytest.mark.browser
def test_the_keys_hold_jogs_only_while_the_keyboard_is_given_to_the_arm(page: Page) -> None:
    panel, browser = page.panel, page.browser
    _button_centre(page, "+x")  # the buttons are on the page
    heard = panel.holds_heard
    _key(page, "keyDown", "KeyW")
    time.sleep(0.5)
    _key(page, "keyUp", "KeyW")
    browser.evaluate("1")  # the page has handled the keys
    assert panel.holds_heard == heard, "W held a jog before the keyboard was given to the arm"
    panel.set_keyboard(True)
    assert panel.keyboard_on and panel.keyboard_box.value
    browser.wait_for("!!(window.ar4simJogKeys && window.ar4simJogKeys.owner === 'left')")
    _key(page, "keyDown", "KeyW")
    _key(page, "keyDown", "KeyJ")
    try:
        _repeats(panel, {"+x", "+yaw"}, 4, 20.0)
    finally:
        _key(page, "keyUp", "KeyW")
    _let_go(panel, {"+yaw"})
    _key(page, "keyUp", "KeyJ")
    _let_go(panel, set())
    panel.set_keyboard(False)
    browser.wait_for("window.ar4simJogKeys.owner === null")
    assert not panel.keyboard_on


# -- on the running system: both arms, a servo_node each ----------------------------------------

@dataclass
class Rig:
    viewer: Any
    joystick: Any


@pytest.fixture(scope="module")
def rig() -> Iterator[Rig]:
    import socket

    from ar4sim.graph import Context
    from ar4sim.viewer.app import Viewer, ViewerOptions
    from system.rig import System, start_system

    world = start_system(["annin_ar4_multi_arm", "gazebo.launch.py"])
    joystick = System(["annin_ar4_multi_arm", "joystick_servo.launch.py"], world.env)
    viewer = None
    context = Context(int(world.env["ROS_DOMAIN_ID"]), router_endpoint=world.env["AR4SIM_ROUTER"])
    try:
        joystick.start()
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        # On sim time, as the launches run it: servo stamps-checks the twists on its clock.
        viewer = Viewer(context, ViewerOptions(port=port, rate_hz=30.0),
                        cli_args=["--ros-args", "-p", "use_sim_time:=true"])
        for namespace in ("/left", "/right"):
            _until(lambda ns=namespace: _teleop(viewer, ns), 60.0,
                   f"no teleop panel for {namespace}")
        yield Rig(viewer, joystick)
    finally:
        if viewer is not None:
            viewer.close()
        context.close()
        joystick.close()
        world.close()


def _teleop(viewer: Any, namespace: str) -> Any:
    try:
        return viewer.panel(namespace).teleop
    except ViewerError:
        return None


def _tip(viewer: Any, namespace: str) -> np.ndarray | None:
    """Return the tip (ee_link) position in the arm's base_link, from the viewer's TF."""
    feed = viewer.feed.robot(namespace)
    root = viewer.panel(namespace).visuals.root
    T_root_base, T_root_tip = feed.tf.lookup(root, "base_link"), feed.tf.lookup(root, "ee_link")
    if T_root_base is None or T_root_tip is None:
        return None
    return (np.linalg.inv(T_root_base) @ T_root_tip)[:3, 3]


def _still(viewer: Any, namespace: str) -> np.ndarray:
    """Return the arm's tip once two reads 0.3 s apart agree (it stands still)."""
    last: list[np.ndarray | None] = [None]

    def steady() -> tuple[np.ndarray] | None:
        time.sleep(0.3)
        now, before = _tip(viewer, namespace), last[0]
        last[0] = now
        if now is None or before is None or np.linalg.norm(now - before) > 2e-4:
            return None
        return (now,)

    (tip,) = _until(steady, 20.0, f"{namespace}'s tip never stood still")
    return np.asarray(tip)


def test_a_held_jog_moves_the_tip_that_way_and_letting_go_stops_it(rig: Rig) -> None:
    viewer = rig.viewer
    arm, panel = viewer.panel("/left"), _teleop(viewer, "/left")
    feed = viewer.feed.robot("/left")
    arm.commands.send_joint_goal(feed.controllers, JOINTS, READY, 1.5)
    _until(lambda: all(abs(feed.joint_positions.get(j, 9.0) - q) < 0.01
                       for j, q in zip(JOINTS, READY, strict=True)), 20.0,
           "the left arm never left the singular home pose")
    right_before = _still(viewer, "/right")
    before = _still(viewer, "/left")
    speed = 0.05
    panel.linear_slider.value = speed
    # A page holding +z: the button's repeats, 20 a second, for 1.5 s.
    sent_before, sim_start = panel.twists_sent, viewer.node.now().nanoseconds
    end = time.monotonic() + 1.5
    while time.monotonic() < end:
        panel.hold("+z", "test page")
        time.sleep(0.05)
    # Let go: the jog lasts its hold timeout past the last repeat, then one zero twist.
    _until(lambda: not panel.held_jogs() and not panel.stream.moving, 2 * HOLD_TIMEOUT_S + 1.0,
           "the jog was not let go")
    sim_held_s = (viewer.node.now().nanoseconds - sim_start) * 1e-9
    sent = panel.twists_sent
    after = _still(viewer, "/left")
    moved = after - before
    assert panel.last_twist is not None and panel.last_twist.zero, "no zero twist on release"
    assert panel.twists_sent == sent, "twists went on after the jog was let go"
    # The stream keeps the node's clock, sim time here, as servo does: 20 twists a second of
    # it (less the TWIST switch's round trip), however fast the world runs on this machine.
    assert sim_held_s > 0.3, f"the world's clock ran {sim_held_s:.2f} s in 1.8 s"
    assert sent - sent_before >= 0.6 * 20 * sim_held_s, (sent - sent_before, sim_held_s)
    # Up in base_link by about speed × time (servo's smoothing and latency take a little).
    expected_m = speed * sim_held_s
    assert 0.5 * expected_m < moved[2] < 1.3 * expected_m + 0.005, (moved, expected_m)
    assert np.linalg.norm(moved[:2]) < 0.25 * moved[2], moved
    assert np.linalg.norm(_tip(viewer, "/right") - right_before) < 1e-3, "the right arm moved"
    _until(lambda: "servo: **" in panel.status_md.content, 5.0,
           lambda: f"no servo status shown: {panel.status_md.content}")
    assert panel.status_code is not None
    assert status_name(panel.status_code) in panel.status_md.content


def test_the_arm_the_pad_drives_is_marked(rig: Rig) -> None:
    viewer = rig.viewer
    left, right = viewer.panel("/left"), viewer.panel("/right")
    # joystick_servo.py makes the first of its arms live, latched on /joystick_servo/live_arm.
    _until(lambda: PAD_MARK in left.folder.label, 10.0,
           lambda: f"the left arm's folder is '{left.folder.label}'")
    assert right.folder.label == "arm right"
    assert left.teleop.is_live and not right.teleop.is_live
    assert PAD_MARK in left.teleop.live_md.content and not right.teleop.live_md.content
    _until(lambda: left.teleop.pad_label.visible, 5.0, "no pad mark at the left arm's tip")
    assert not right.teleop.pad_label.visible


def test_pause_holds_servo_and_the_jogs_until_resumed(rig: Rig) -> None:
    panel = _teleop(rig.viewer, "/right")
    panel.toggle_pause()
    _until(lambda: panel.paused, 10.0, lambda: f"servo was not paused ({panel.said})")
    assert panel.said == "servo paused" and panel.pause_button.label == "Resume servo"
    _until(lambda: panel.status_md.content == "servo: **paused**", 5.0,
           lambda: f"the status line says {panel.status_md.content}")
    sent = panel.twists_sent
    end = time.monotonic() + 0.5
    while time.monotonic() < end:
        panel.hold("-x", "test page")
        time.sleep(0.05)
    assert panel.twists_sent == sent, "a paused servo was sent twists"
    panel.toggle_pause()
    _until(lambda: not panel.paused, 10.0, lambda: f"servo did not resume ({panel.said})")
    assert panel.said == "servo resumed" and panel.pause_button.label == "Pause servo"
