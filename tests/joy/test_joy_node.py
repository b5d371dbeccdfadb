"""joy_node and game_controller_node on a graph, reading SDL virtual pads of this process."""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

import pytest

from ar4sim.graph import Context, Node, SingleThreadedExecutor
from ar4sim.joy import layout as L
from ar4sim.joy.scaling import HAT_LEFT, HAT_UP
from ar4sim.nodes.joy import node as joy_node
from ar4sim.nodes.registry import RunContext
from system.rig import graph_env

from .virtual_pad import VirtualPad

JOY = "sensor_msgs/msg/Joy"
WAITING = "no joystick at device_id 0 (SDL sees 0 joysticks); waiting for one to be plugged in"
XBOX_REST = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0]


class Probe:
    """The test's node: every Joy on /joy, and a JoyFeedback publisher."""

    def __init__(self, context: Context) -> None:
        self.node = Node(context, "joy_probe")
        self.store = context.store
        self.messages: list[Any] = []
        self.node.create_subscription(JOY, "/joy", self.messages.append, 10)
        self.feedback = self.node.create_publisher("sensor_msgs/msg/JoyFeedback",
                                                   "/joy/set_feedback", 10)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        executor = SingleThreadedExecutor()
        executor.add_node(self.node)
        while not self._stop.is_set():
            executor.spin_once(0.02)
        executor.shutdown()

    def last(self) -> tuple[list[float], list[int]] | None:
        """Return the axes and buttons of the latest message."""
        if not self.messages:
            return None
        msg = self.messages[-1]
        return [float(a) for a in msg.axes], [int(b) for b in msg.buttons]

    def close(self) -> None:
        self._stop.set()
        self._thread.join(5)
        self.node.destroy_node()


def wait_for(check: Callable[[], bool], timeout_s: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if check():
            return True
        time.sleep(0.02)
    return check()


@pytest.fixture(scope="module")
def context() -> Iterator[Context]:
    env = graph_env()
    ctx = Context(int(env["ROS_DOMAIN_ID"]), router_endpoint=env["AR4SIM_ROUTER"])
    yield ctx
    ctx.close()


@pytest.fixture
def probe(context: Context) -> Iterator[Probe]:
    p = Probe(context)
    yield p
    p.close()


@pytest.fixture
def pads() -> Iterator[list[VirtualPad]]:
    made: list[VirtualPad] = []
    yield made
    for pad in made:
        pad.detach()


class Running:
    """A node's main in a thread of this process, as a launch runs it embedded."""

    def __init__(self, context: Context, main: Callable[[RunContext], int],
                 params: list[str]) -> None:
        args = ["--ros-args"] + [a for p in params for a in ("-p", p)]
        self.run = RunContext(argv=args, graph=context)
        self.code: list[int] = []
        self.thread = threading.Thread(target=lambda: self.code.append(main(self.run)),
                                       daemon=True)
        self.thread.start()

    def stop(self) -> int | None:
        self.run.shutdown.set()
        self.thread.join(10)
        return self.code[0] if self.code else None


def test_joy_node_waits_then_follows_a_pad_through_unplug_and_replug(
    context: Context, probe: Probe, pads: list[VirtualPad], caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.DEBUG, logger="ar4sim")
    node = Running(context, joy_node.main, ["autorepeat_rate:=10.0"])
    try:
        # No pad: the waiting line, the node stays up, nothing on /joy.
        assert wait_for(lambda: WAITING in caplog.text), caplog.text
        time.sleep(0.4)
        assert node.thread.is_alive() and not probe.messages

        # A pad plugged in after the start is picked up; at rest the triggers read +1.
        pad = VirtualPad("Test Pad")
        pads.append(pad)
        assert wait_for(lambda: probe.last() == (XBOX_REST, [0] * 11)), probe.last()
        assert "Opened joystick: Test Pad (device_id 0)" in caplog.text
        msg = probe.messages[-1]
        assert msg.header.frame_id == "joy"
        assert abs(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9 - time.time()) < 5

        # Sticks: left/up positive; a trigger fully pressed reads -1; buttons in joy_node's
        # Xbox slots (Back 6, Start 7); the D-pad as axes 6 and 7.
        pad.axis(L.AXIS_LEFTX, -32768)
        pad.axis(L.AXIS_LEFTY, -32768)
        pad.axis(L.AXIS_RIGHTX, 32767)
        pad.axis(L.AXIS_RIGHTY, 32767)
        pad.axis(L.AXIS_TRIGGERLEFT, 32767)
        for button in (L.BUTTON_A, L.BUTTON_LEFTSHOULDER, L.BUTTON_BACK, L.BUTTON_START,
                       L.BUTTON_DPAD_LEFT, L.BUTTON_DPAD_DOWN):
            pad.button(button, True)
        axes = [1.0, 1.0, -1.0, -1.0, -1.0, 1.0, 1.0, -1.0]
        buttons = [1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0]
        assert wait_for(lambda: probe.last() == (axes, buttons)), probe.last()
        pad.button(L.BUTTON_BACK, False)
        buttons[6] = 0
        assert wait_for(lambda: probe.last() == (axes, buttons)), probe.last()

        # Rumble: TYPE_RUMBLE id 0 reaches the pad; an LED request does not.
        led = probe.store.new("sensor_msgs/msg/JoyFeedback", type=0, id=0, intensity=1.0)
        probe.feedback.publish(led)
        rumble = probe.store.new("sensor_msgs/msg/JoyFeedback", type=1, id=0, intensity=0.5)
        assert wait_for(lambda: (probe.feedback.publish(rumble), bool(pad.rumbles))[1])
        assert pad.rumbles[0] == (32768, 32768)
        assert "feedback type 0 is not TYPE_RUMBLE" in caplog.text

        # Unplugged: a log line, and nothing published while it is away.
        pad.detach()
        assert wait_for(lambda: "'Test Pad' (device_id 0) was unplugged" in caplog.text)
        time.sleep(0.15)
        count = len(probe.messages)
        time.sleep(0.5)  # five autorepeat periods
        assert len(probe.messages) == count
        assert node.thread.is_alive()

        # Plugged in again: publishing again, from the rest state.
        count = len(probe.messages)
        again = VirtualPad("Test Pad")
        pads.append(again)
        assert wait_for(lambda: len(probe.messages) > count + 1)
        assert probe.last() == (XBOX_REST, [0] * 11)
        assert caplog.text.count("Opened joystick: Test Pad") == 2
    finally:
        code = node.stop()
    assert code == 0


def test_game_controller_node_order_and_device_name(
    context: Context, probe: Probe, pads: list[VirtualPad], caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.INFO, logger="ar4sim")
    first, second = VirtualPad("Pad One"), VirtualPad("Pad Two")
    pads.extend([first, second])
    node = Running(context, joy_node.game_controller_main,
                   ["device_name:=Pad Two", "autorepeat_rate:=0.0", "deadzone:=0"])
    try:
        assert wait_for(lambda: "Opened joystick: Pad Two (device_id 1)" in caplog.text)
        # Without autorepeat only changes publish: Pad One's buttons are not this node's.
        first.button(L.BUTTON_A, True)
        time.sleep(0.3)
        assert not probe.messages
        # SDL's order: BACK 4, START 6, LB 9; triggers rest at 0 and reach -1.
        second.button(L.BUTTON_BACK, True)
        second.button(L.BUTTON_START, True)
        second.button(L.BUTTON_LEFTSHOULDER, True)
        second.axis(L.AXIS_TRIGGERRIGHT, 32767)
        second.axis(L.AXIS_LEFTY, 16384)
        buttons = [0] * 21
        buttons[4] = buttons[6] = buttons[9] = 1
        axes = [0.0, -16384 / 32767, 0.0, 0.0, 0.0, -1.0]
        assert wait_for(lambda: probe.last() is not None and probe.last()[1] == buttons)
        assert wait_for(lambda: probe.last() == (pytest.approx(axes, abs=1e-7), buttons)), \
            probe.last()
    finally:
        code = node.stop()
    assert code == 0


def test_a_pad_without_mapping_is_read_raw_and_refused_by_game_controller_node(
    context: Context, probe: Probe, pads: list[VirtualPad], caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.INFO, logger="ar4sim")
    raw = VirtualPad("Raw Stick", controller=False, axes=2, buttons=3, hats=1)
    pads.append(raw)
    gc = Running(context, joy_node.game_controller_main, [])
    node = Running(context, joy_node.main, ["coalesce_interval_ms:=0"])
    try:
        assert wait_for(lambda: "has no GameController mapping" in caplog.text), caplog.text
        assert wait_for(lambda: "publishing the raw SDL Joystick order" in caplog.text)
        # Axes, then the hat's pair (left +1, up +1), then buttons.
        raw.axis(1, 32767)
        raw.hat(0, HAT_LEFT | HAT_UP)
        raw.button(2, True)
        assert wait_for(lambda: probe.last() == ([0.0, -1.0, 1.0, 1.0], [0, 0, 1])), \
            probe.last()
        assert gc.thread.is_alive()
    finally:
        codes = (gc.stop(), node.stop())
    assert codes == (0, 0)


@pytest.mark.parametrize(
    ("param", "expected"),
    [("deadzone:=1.5", "parameter 'deadzone' = 1.5 is not valid: it must be a number in [0, 1]"),
     ("coalesce_interval_ms:=-2", "parameter 'coalesce_interval_ms' = -2 is not valid"),
     ("device_id:=left", "parameter 'device_id' is declared INTEGER")],
)
def test_bad_parameter_is_a_clear_error_and_exit_1(
    context: Context, caplog: pytest.LogCaptureFixture, param: str, expected: str
) -> None:
    caplog.set_level(logging.INFO, logger="ar4sim")
    node = Running(context, joy_node.main, [param])
    node.thread.join(10)
    assert node.code == [1]
    assert expected in caplog.text
