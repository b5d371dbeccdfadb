"""How an operator works the emulated box: a console on stdin, and services on the graph.

The console takes one command a line (`estop`, `release`, `fault SPEC`, `status`, ...). On the
graph the node `/ar4_emulator` offers `~/estop` (std_srvs/srv/SetBool: true presses and holds the
button, false releases it), `~/fault` (std_msgs/msg/String topic: a fault as `inject` takes it)
and publishes `~/joint_states` (sensor_msgs/msg/JointState, the joints' physical pose in the URDF
frame) so that a viewer can show where the emulated arm really is.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TextIO

from ar4sim.emulator.faults import FaultError
from ar4sim.emulator.hardware import Emulator
from ar4sim.emulator.options import EmulatorError

if TYPE_CHECKING:
    from ar4sim.graph import Context

NODE_NAME = "ar4_emulator"
JOINT_STATE_PERIOD_S = 0.05
GRIPPER_OPEN_ANGLE_DEG = 35.0
"""gripper_driver.yaml's open servo angle, for showing the jaws (0° is closed, 0 m)."""
GRIPPER_OPEN_M = 0.014

HELP = """commands:
  estop | e          press and hold the e-stop button
  release | r        release the button (the firmware stays stopped until the driver sends RE)
  fault SPEC         inject a fault: drop, garble[:N], stall, latency:MS, version:V, resume,
                     each optionally prefixed nano: (e.g. 'fault nano:stall')
  current AMPS       the current the gripper's sensor measures
  status | s         joints, e-stop, calibration, model
  help | ?           this list
  quit | q           stop the emulator"""


class QuitRequested(Exception):
    """The operator asked the console to stop the emulator."""


def status_text(emu: Emulator) -> str:
    """Return one line on the emulator's state: model, calibration, e-stop, JP angles."""
    angles = " ".join(f"{a + 0.0:.2f}" for a in emu.joint_degrees())
    estop = "held" if emu.estop_held else ("latched" if emu.estop_latched else "clear")
    model = emu.model or "none yet"
    calibrated = "calibrating" if emu.calibrating else ("yes" if emu.calibrated else "no")
    gripper = f", gripper {emu.gripper_angle():g}°" if emu.nano_device else ""
    return (
        f"model {model}, calibrated {calibrated}, e-stop {estop}, "
        f"JP [{angles}]°{gripper}"
    )


def execute(emu: Emulator, line: str) -> str:
    """Run one console command on `emu`; return what to print. Raises QuitRequested on quit."""
    words = line.split()
    if not words:
        return ""
    verb, rest = words[0].lower(), words[1:]
    if verb in ("estop", "e"):
        emu.press_estop()
        return "e-stop pressed and held"
    if verb in ("release", "r"):
        emu.release_estop()
        return "e-stop released; the firmware stays stopped until the driver sends RE"
    if verb == "fault":
        if len(rest) != 1:
            return "fault takes one SPEC, e.g. 'fault garble' or 'fault nano:stall'"
        try:
            emu.inject(rest[0])
        except (FaultError, EmulatorError) as exc:
            return str(exc)
        return f"fault {rest[0]} injected"
    if verb == "current":
        try:
            amps = float(rest[0]) if len(rest) == 1 else math.nan
        except ValueError:
            amps = math.nan
        if not math.isfinite(amps):
            return "current takes one number of amperes, e.g. 'current 2.5'"
        try:
            emu.set_gripper_current(amps)
        except EmulatorError as exc:
            return str(exc)
        return f"gripper current {amps:g} A"
    if verb in ("status", "s"):
        return status_text(emu)
    if verb in ("help", "?", "h"):
        return HELP
    if verb in ("quit", "q", "exit"):
        raise QuitRequested
    return f"unknown command {words[0]!r}; type 'help' for the list"


def run_console(emu: Emulator, stream: TextIO, say: Callable[[str], None]) -> bool:
    """Read commands from `stream`, printing each answer; return True on quit, False at its end."""
    for line in stream:
        try:
            answer = execute(emu, line)
        except QuitRequested:
            return True
        if answer:
            say(answer)
    return False


class GraphControl:
    """The emulator's node on the graph: the e-stop service, the fault topic and joint states.

    What it does shows in the emulator's own log; `say` gets what it refused (a bad fault).
    """

    def __init__(self, ctx: Context, emu: Emulator, say: Callable[[str], None]) -> None:
        from ar4sim.graph import Node, SingleThreadedExecutor

        self._emu = emu
        self._say = say
        self.node = Node(ctx, NODE_NAME, start_parameter_services=False)
        self._store = ctx.store
        self.node.create_service("std_srvs/srv/SetBool", "~/estop", self._on_estop)
        self.node.create_subscription("std_msgs/msg/String", "~/fault", self._on_fault, 10)
        self._joints = self.node.create_publisher(
            "sensor_msgs/msg/JointState", "~/joint_states", 10
        )
        self.node.create_timer(JOINT_STATE_PERIOD_S, self._publish_joints)
        self._executor = SingleThreadedExecutor()
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._executor.spin, name="ar4-emulator-graph",
                                        daemon=True)
        self._thread.start()

    def _on_estop(self, request: Any, response: Any) -> Any:
        if request.data:
            self._emu.press_estop()
            response.message = "e-stop pressed and held"
        else:
            self._emu.release_estop()
            response.message = "e-stop released; latched until the driver sends RE"
        response.success = True
        return response

    def _on_fault(self, message: Any) -> None:
        try:
            self._emu.inject(str(message.data))
        except (FaultError, EmulatorError) as exc:
            self._say(str(exc))

    def _publish_joints(self) -> None:
        positions = self._emu.urdf_joint_radians(physical=True)
        names = [f"joint_{i + 1}" for i in range(len(positions))]
        if self._emu.nano_device is not None:
            jaw = self._emu.gripper_angle() / GRIPPER_OPEN_ANGLE_DEG * GRIPPER_OPEN_M
            names += ["gripper_jaw1_joint", "gripper_jaw2_joint"]
            positions += [jaw, jaw]
        header = self._store.new("std_msgs/msg/Header", stamp=self.node.now().to_msg())
        self._joints.publish(
            self._store.new(
                "sensor_msgs/msg/JointState", header=header, name=names, position=positions
            )
        )

    def close(self) -> None:
        """Stop spinning and leave the graph."""
        self._executor.shutdown(timeout_s=2.0)
        self._thread.join(timeout=2.0)
        self.node.destroy_node()

