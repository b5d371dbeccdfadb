"""One arm's "Teleop" folder: jog the end effector through the arm's `servo_node`.

Press and hold a jog button (or, with "keyboard jogs this arm" on, its key) and servo moves the
tip along or about an axis of `base_link` at the speed of the sliders; let go and it stops. The
folder also pauses and resumes servo, shows servo's status as it changes, and marks the arm the
gamepad drives (`/joystick_servo/live_arm`).

viser reports a held button as repeated hold messages (`GuiButtonHandle.on_hold`), not as a
press and a release: a jog is held while they keep coming (`teleop.HeldJogs`). The keyboard
uses the same path: a small script in the folder's HTML turns a key's down and up into a press
and release of its button, so a key and a button behave alike.

Threads: the page's handlers (viser's threads) and the graph's answers only record; the twists
go out from a node timer every `STREAM_PERIOD_S` (the executor's thread, never the pose loop),
and `tick`, run by the viewer's pose loop, updates the status line and the marks.
"""

from __future__ import annotations

import html
import json
import threading
import time
from typing import TYPE_CHECKING, Any

from ar4sim.viewer.errors import ViewerError
from ar4sim.viewer.graph_feed import in_namespace
from ar4sim.viewer.scene import pose_of
from ar4sim.viewer.service_calls import call_service
from ar4sim.viewer.teleop import (
    DEFAULT_ANGULAR_RAD_S,
    DEFAULT_LINEAR_M_S,
    HOLD_HZ,
    JOGS,
    MAX_ANGULAR_RAD_S,
    MAX_LINEAR_M_S,
    STREAM_PERIOD_S,
    TWIST_FRAME,
    HeldJogs,
    JogStream,
    KeyboardSeat,
    Twist,
    live_namespace,
    status_name,
)

if TYPE_CHECKING:
    from ar4sim.graph import Node
    from ar4sim.viewer.arm_panel import ArmPanel
    from ar4sim.viewer.tf_buffer import Matrix

SERVO_NODE = "servo_node"
TWIST_TOPIC = f"{SERVO_NODE}/delta_twist_cmds"
STATUS_TOPIC = f"{SERVO_NODE}/status"
SWITCH_SERVICE = f"{SERVO_NODE}/switch_command_type"
PAUSE_SERVICE = f"{SERVO_NODE}/pause_servo"
LIVE_ARM_TOPIC = "/joystick_servo/live_arm"
TWIST_COMMAND_TYPE = 1  # moveit_msgs/srv/ServoCommandType TWIST
#: A servo that said nothing for this long is shown as silent (it publishes every cycle).
STATUS_SILENT_S = 1.0
PAD_MARK = "the pad drives this arm"
PAD_LABEL_OFFSET_M = 0.06


def has_servo(node: Node, namespace: str) -> bool:
    """Return whether a servo_node serves `<namespace>/servo_node/switch_command_type` now."""
    return bool(node.context.graph.service_servers(in_namespace(namespace, SWITCH_SERVICE)))


def keyboard_script(arm: str, keys: dict[str, str] | None) -> str:
    """Return the HTML whose script binds `keys` (KeyboardEvent.code → button id) for `arm`.

    viser renders a panel's HTML with innerHTML, where a <script> never runs but an image's
    error handler does. The script is installed once per page; each arm's HTML then takes or
    gives up the keys. Keys typed into an input field, or with Ctrl/Alt/Meta, are left alone;
    while an arm holds them, W A S D Q E no longer move the camera.
    """
    enable = "true" if keys is not None else "false"
    source = (
        "(function(){var w=window,r=w.ar4simJogKeys;"
        "if(!r){r=w.ar4simJogKeys={owner:null,keys:{},held:{}};"
        "var form=function(t){return !!t&&(t.tagName==='INPUT'||t.tagName==='TEXTAREA'"
        "||t.tagName==='SELECT'||t.isContentEditable);};"
        "var fire=function(id,type){var b=document.getElementById(id);if(b){b.dispatchEvent("
        "new PointerEvent(type,{bubbles:true,cancelable:true,button:0,pointerId:41,"
        "isPrimary:true}));}};"
        "var up=function(code){var id=r.held[code];if(id){delete r.held[code];"
        "fire(id,'pointerup');}};"
        "r.release=function(){Object.keys(r.held).forEach(up);};"
        "w.addEventListener('keydown',function(e){var id=r.keys[e.code];"
        "if(!id||e.ctrlKey||e.metaKey||e.altKey||form(e.target))return;"
        "e.preventDefault();e.stopImmediatePropagation();"
        "if(r.held[e.code])return;r.held[e.code]=id;fire(id,'pointerdown');},true);"
        "w.addEventListener('keyup',function(e){if(r.held[e.code]){"
        "e.stopImmediatePropagation();up(e.code);}},true);"
        "w.addEventListener('blur',function(){r.release();});}"
        f"var arm={json.dumps(arm)};"
        f"if({enable}){{r.release();r.owner=arm;r.keys={json.dumps(keys or {})};}}"
        "else if(r.owner===arm){r.release();r.owner=null;r.keys={};}})();"
    )
    return (f'<img alt="" src="data:," style="display:none" '
            f'onerror="{html.escape(source, quote=True)}">')


class TeleopPanel:
    """The teleop GUI of one arm and the twists it sends that arm's servo."""

    def __init__(self, arm: ArmPanel, node: Node, keyboard: KeyboardSeat) -> None:
        from ar4sim.graph import DurabilityPolicy, QoSProfile

        self.arm = arm
        self.node = node
        self.keyboard = keyboard
        self.store = node.context.store
        self.namespace = arm.robot.namespace
        self._lock = threading.Lock()
        self.held = HeldJogs()
        self.stream = JogStream()
        self.twists_sent = 0
        self.holds_heard = 0  # hold reports from pages and keys, for tests and tools
        self.last_twist: Twist | None = None
        self.status_code: int | None = None
        self.status_message = ""
        self._status_at = 0.0
        self.live_arm: str | None = None
        self.paused = False
        self._twist_mode = "no"  # no | asking | yes: servo switched to TWIST
        self._removed = False
        self._shown_status = ""
        self._shown_live: bool | None = None
        self.said = ""  # the last line the panel said (an error, a pause), for tests and tools
        self._build_gui(arm.server)
        self.twist_publisher = node.create_publisher(
            "geometry_msgs/msg/TwistStamped", self.name(TWIST_TOPIC), 10)
        self.switch_client = node.create_client("moveit_msgs/srv/ServoCommandType",
                                                self.name(SWITCH_SERVICE))
        self.pause_client = node.create_client("std_srvs/srv/SetBool", self.name(PAUSE_SERVICE))
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self._subscriptions = [
            node.create_subscription("moveit_msgs/msg/ServoStatus", self.name(STATUS_TOPIC),
                                     self._on_status, 1),
            node.create_subscription("std_msgs/msg/String", LIVE_ARM_TOPIC, self._on_live,
                                     latched),
        ]
        self.pad_label = arm.server.scene.add_label(
            f"/teleop/{arm.robot.label}_pad", "pad", visible=False)
        # The stream's own timer: the pose loop slows to 2 Hz while no page is open, too slow
        # for servo's 0.5 s command timeout; the executor's thread never waits on the page.
        self.timer = node.create_timer(STREAM_PERIOD_S, self._stream_tick)
        arm.server.on_client_disconnect(self._on_disconnect)

    def name(self, relative: str) -> str:
        """Return the full name of one of the servo's interfaces."""
        return in_namespace(self.namespace, relative)

    # -- the GUI ------------------------------------------------------------------------------
    def _build_gui(self, server: Any) -> None:
        gui = server.gui
        with self.arm.folder:
            self.folder = gui.add_folder("Teleop")
        with self.folder:
            self.status_md = gui.add_markdown("*servo: no status yet*")
            self.live_md = gui.add_markdown("")
            self.linear_slider = gui.add_slider(
                "linear speed (m/s)", min=0.005, max=MAX_LINEAR_M_S, step=0.005,
                initial_value=DEFAULT_LINEAR_M_S)
            self.angular_slider = gui.add_slider(
                "angular speed (rad/s)", min=0.05, max=MAX_ANGULAR_RAD_S, step=0.05,
                initial_value=DEFAULT_ANGULAR_RAD_S)
            self.buttons: dict[str, Any] = {}
            for title, turning in (("move in base_link (hold)", False),
                                   ("turn about base_link (hold)", True)):
                with gui.add_folder(title):
                    for j in JOGS:
                        if j.angular == turning:
                            button = gui.add_button(f"{j.name} ({j.key[-1]})")
                            button.on_hold(lambda event, name=j.name: self._on_hold(name, event),
                                           callback_hz=HOLD_HZ)
                            self.buttons[j.name] = button
            self.stop_button = gui.add_button("Stop jogging")
            self.pause_button = gui.add_button("Pause servo")
            self.keyboard_box = gui.add_checkbox(
                "keyboard jogs this arm", False,
                hint="W/S ±x, A/D ±y, Q/E ±z, U/O ±roll, I/K ±pitch, J/L ±yaw (base_link); "
                     "while on, these keys do not move the camera")
            self.keys_html = gui.add_html(keyboard_script(self.arm.robot.label, None))
            self.says_md = gui.add_markdown("")
        self.stop_button.on_click(lambda _e: self.stop())
        self.pause_button.on_click(lambda _e: self.toggle_pause())
        self.keyboard_box.on_update(lambda _e: self.set_keyboard(bool(self.keyboard_box.value)))

    def _say(self, text: str) -> None:
        self.said = text
        self.says_md.content = text

    # -- jogs (viser's threads) ---------------------------------------------------------------
    def _on_hold(self, name: str, event: Any) -> None:
        self.hold(name, getattr(event, "client_id", None))

    def hold(self, name: str, source: object = None) -> None:
        """Hold jog `name` for `source` (a page) now; it must be held again within the timeout."""
        with self._lock:
            self.holds_heard += 1
            self.held.hold(name, source, time.monotonic())

    def release(self, name: str, source: object = None) -> None:
        """Let go of jog `name` held by `source`."""
        with self._lock:
            self.held.release(name, source)

    def stop(self) -> None:
        """Let go of every jog (buttons still pressed are ignored until released)."""
        with self._lock:
            self.held.stop_all(time.monotonic())
        self._say("stopped jogging")

    def _on_disconnect(self, client: Any) -> None:
        with self._lock:
            self.held.drop_source(getattr(client, "client_id", None))

    def held_jogs(self) -> frozenset[str]:
        """Return the jogs held now."""
        with self._lock:
            return self.held.held(time.monotonic())

    def speeds(self) -> tuple[float, float]:
        """Return the sliders' linear (m/s) and angular (rad/s) speeds."""
        return float(self.linear_slider.value), float(self.angular_slider.value)

    # -- keyboard -----------------------------------------------------------------------------
    def set_keyboard(self, on: bool) -> None:
        """Give this arm the page's jog keys (taking them from another arm), or give them up."""
        label = self.arm.robot.label
        if on:
            previous = self.keyboard.take(self)
            if isinstance(previous, TeleopPanel):
                previous.set_keyboard(False)
            # The script presses the buttons by their element id, which viser gives each
            # button as its uuid (viser keeps it on the handle's private state).
            keys = {j.key: str(self.buttons[j.name]._impl.uuid) for j in JOGS}
            self.keys_html.content = keyboard_script(label, keys)
        else:
            self.keyboard.leave(self)
            self.keys_html.content = keyboard_script(label, None)
        if bool(self.keyboard_box.value) != on:
            self.keyboard_box.value = on

    @property
    def keyboard_on(self) -> bool:
        """Return whether the page's jog keys drive this arm."""
        return self.keyboard.owner is self

    # -- servo: mode, pause, status ----------------------------------------------------------
    def _call(self, client: Any, request: Any, done: Any) -> None:
        call_service(self.node, client, request, done, "teleop panel")

    def _switch_to_twist(self) -> None:
        self._twist_mode = "asking"

        def done(response: Any, error: str) -> None:
            if response is not None and response.success:
                self._twist_mode = "yes"
                return
            self._twist_mode = "no"  # asked again at the next press
            self._say(f"servo did not switch to TWIST: {error or 'success false'}")

        self._call(self.switch_client,
                   self.switch_client.new_request(command_type=TWIST_COMMAND_TYPE), done)

    def toggle_pause(self) -> None:
        """Ask servo to pause (or to resume when paused)."""
        pause = not self.paused
        what = "pause" if pause else "resume"

        def done(response: Any, error: str) -> None:
            if response is None or not response.success:
                self._say(f"{what} servo failed: {error or 'success false'}")
                return
            self.paused = pause
            self.pause_button.label = "Resume servo" if pause else "Pause servo"
            self._say(f"servo {'paused' if pause else 'resumed'}")

        with self._lock:
            self.held.stop_all(time.monotonic())
        self._call(self.pause_client, self.pause_client.new_request(data=pause), done)

    def _on_status(self, msg: Any) -> None:
        self.status_code, self.status_message = int(msg.code), str(msg.message)
        self._status_at = time.monotonic()

    def _on_live(self, msg: Any) -> None:
        self.live_arm = str(msg.data)

    @property
    def is_live(self) -> bool:
        """Return whether the gamepad drives this arm."""
        return self.live_arm is not None and live_namespace(self.live_arm) == self.namespace

    def status_text(self) -> str:
        """Return the status line: servo's status name and message, or why there is none."""
        if self.paused:
            return "servo: **paused**"
        if self.status_code is None:
            return "*servo: no status yet*"
        text = f"servo: **{status_name(self.status_code)}** ({self.status_message})"
        if time.monotonic() - self._status_at > STATUS_SILENT_S:
            text += f", *silent for {time.monotonic() - self._status_at:.0f} s*"
        return text

    # -- the stream (the executor's thread) ---------------------------------------------------
    def _stream_tick(self) -> None:
        if self._removed:
            return
        held = self.held_jogs()
        if self.paused:
            self.stream.reset()
            return
        if held and self._twist_mode != "yes":
            if self._twist_mode == "no":
                self._switch_to_twist()
            return  # servo drops twists until it takes them
        try:
            linear, angular = self.speeds()
            # The timer's own clock (sim time with use_sim_time), so that its ticks fall due.
            now_s = self.node.now().nanoseconds * 1e-9
            twist = self.stream.step(held, linear, angular, now_s)
        except ViewerError as exc:
            self._say(str(exc))
            return
        if twist is not None:
            self._publish(twist)

    def _publish(self, twist: Twist) -> None:
        msg = self.store.new("geometry_msgs/msg/TwistStamped")
        # The node's clock: sim time where the viewer runs with use_sim_time, as servo does.
        msg.header.stamp = self.node.now().to_msg()
        msg.header.frame_id = TWIST_FRAME
        msg.twist.linear.x, msg.twist.linear.y, msg.twist.linear.z = twist.linear
        msg.twist.angular.x, msg.twist.angular.y, msg.twist.angular.z = twist.angular
        self.twist_publisher.publish(msg)
        self.twists_sent += 1
        self.last_twist = twist

    # -- the viewer's loop --------------------------------------------------------------------
    def tick(self, T_world_ee: Matrix | None) -> None:
        """Show servo's status and whether the pad drives this arm."""
        status = self.status_text()
        if status != self._shown_status:
            self._shown_status = status
            self.status_md.content = status
        live = self.is_live
        if live != self._shown_live:
            self._shown_live = live
            base = f"arm {self.arm.robot.label}"
            self.arm.folder.label = f"{base} — {PAD_MARK}" if live else base
            self.live_md.content = f"**{PAD_MARK}**" if live else ""
            self.pad_label.visible = live and T_world_ee is not None
        if live and T_world_ee is not None:
            _wxyz, (x, y, z) = pose_of(T_world_ee)
            position = (x, y, z + PAD_LABEL_OFFSET_M)
            if tuple(self.pad_label.position) != position:
                self.pad_label.position = position
            if not self.pad_label.visible:
                self.pad_label.visible = True

    def remove(self) -> None:
        """Take the folder and the mark off the page, stop streaming and leave the graph."""
        self._removed = True
        self.keyboard.leave(self)
        self.node.destroy_timer(self.timer)
        for subscription in self._subscriptions:
            self.node.destroy_subscription(subscription)
        self.node.destroy_client(self.switch_client)
        self.node.destroy_client(self.pause_client)
        self.node.destroy_publisher(self.twist_publisher)
        self.folder.remove()
        self.pad_label.remove()
