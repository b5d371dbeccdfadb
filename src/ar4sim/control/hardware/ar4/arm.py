"""`annin_ar4_driver/ARHardwareInterface`: the AR4 arm on its Teensy, with the guard in front.

Lifecycle as upstream (open, handshake and optional calibration in on_init; RE in on_activate),
with the places where upstream hangs or moves unsafely made safe:
- every reply has a deadline (a silent board is an error, not a hang);
- a version or model mismatch fails on_init at once, naming both sides (retries only when
  `handshake_retries` asks for them);
- read()/write() return ERROR on any link fault, after a best-effort stop (MV zeros);
- on_activate sends MV zeros before anything else; on_deactivate, on_error and shutdown stop too;
- commands pass the guard (limits, speed, self-collision, watchdog, calibration, e-stop) first.
Freshness: after each write the command buffers are set to NaN, so a value still NaN at the next
write means no controller commanded in between (the guard's watchdog counts that).
"""

from __future__ import annotations

import atexit
import math
import time
from typing import Any

from ar4sim.control.errors import ControlError
from ar4sim.control.hardware.ar4.conversions import (
    ReplyError,
    deg_to_rad,
    firmware_to_urdf_rad,
    rad_to_deg,
    urdf_rad_to_firmware,
)
from ar4sim.control.hardware.ar4.serial_component import (
    ParameterProblem,
    SerialComponent,
    bool_param,
    float_param,
    int_param,
)
from ar4sim.control.hardware.ar4.teensy_link import (
    DEFAULT_BAUD,
    LinkError,
    LinkTimeout,
    TeensyLink,
)
from ar4sim.control.hardware.info import HardwareInfo
from ar4sim.control.interfaces import (
    HW_IF_POSITION,
    HW_IF_VELOCITY,
    CommandInterface,
    StateInterface,
)
from ar4sim.control.return_type import CallbackReturn, ReturnType
from ar4sim.description.errors import DescriptionError as DescriptionFailure

PLUGIN_NAME = "annin_ar4_driver/ARHardwareInterface"
MODELS = ("mk1", "mk2", "mk3")
JOINT_COUNT = 6
DEFAULT_VELOCITY_LIMIT = 1.0472  # rad/s: 60 deg/s, the firmware's and the URDF's limit
def check_calib_sequence(sequence: str) -> str:
    """Return `sequence` when the firmware can run it, else raise ParameterProblem saying why.

    Upstream checks only the length; a repeated or missing joint digit leaves a joint
    uncalibrated without a word, so here every joint 0-5 must appear exactly once.
    """
    if len(sequence) != 7:
        raise ParameterProblem(f"Invalid calib_sequence length: {len(sequence)}. Expected: 7 "
                               f"(got {sequence!r}; e.g. '0012345')")
    if sequence[0] not in "0123":
        raise ParameterProblem(f"calib_sequence {sequence!r}: the first digit (grouping) must be "
                               "0 (all together), 1 (two groups), 2 (three) or 3 (one by one)")
    joints = sequence[1:]
    if sorted(joints) != list("012345"):
        raise ParameterProblem(f"calib_sequence {sequence!r}: digits 2-7 must name joints 0-5 "
                               "(0 = joint_1) each exactly once")
    return sequence


class ARHardwareInterface(SerialComponent):
    """The arm's six joints over the Teensy: position/velocity states and commands."""

    def __init__(self, link_factory: Any = None) -> None:
        super().__init__()
        # A test may hand in its own link opener; the default opens pyserial.
        self._link_factory = link_factory or TeensyLink.open
        self.link: TeensyLink | None = None
        self.guard: Any = None
        self.joints: list[str] = []
        self.offsets_deg: list[float] = []
        self.model = ""
        self.port = ""
        self.velocity_mode = True
        self.estopped = False
        self.firmware_version = ""
        self.calibration_counts: list[int] = []
        self._settings: dict[str, Any] = {}
        self._pos_state: list[StateInterface] = []
        self._vel_state: list[StateInterface] = []
        self._pos_cmd: list[CommandInterface] = []
        self._vel_cmd: list[CommandInterface] = []
        self._measured_rad: list[float] = []
        self._exit_hook = False
        self._hold_once = False

    # set-up ---------------------------------------------------------------------------------
    def on_init(self, info: HardwareInfo) -> CallbackReturn:
        """Read the parameters, open the Teensy, shake hands and calibrate when asked."""
        super().on_init(info)
        try:
            self._read_parameters(info)
            self._build_interfaces(info)
            self.guard = self._make_guard(info)
        except (ParameterProblem, ValueError, ControlError, DescriptionFailure) as exc:
            return self._fail(f"{info.name}: {exc}")
        try:
            self._connect()
        except LinkError as exc:
            self._close()
            return self._fail(str(exc))
        if self._settings["calibrate"]:
            try:
                self._calibrate()
            except (LinkError, ReplyError) as exc:
                self._stop_quietly()
                self._close()
                return self._fail(f"calibration failed: {exc}")
        if not self._exit_hook:
            atexit.register(self._stop_at_exit)
            self._exit_hook = True
        return CallbackReturn.SUCCESS

    def _read_parameters(self, info: HardwareInfo) -> None:
        params = dict(info.hardware_parameters)
        model = params.get("ar_model", "").strip()
        if model not in MODELS:
            raise ParameterProblem(f"hardware parameter 'ar_model' = {model!r}; valid: "
                                   + ", ".join(MODELS))
        port = params.get("serial_port", "").strip()
        if not port:
            raise ParameterProblem("hardware parameter 'serial_port' is missing (the Teensy's "
                                   "device, e.g. /dev/ttyACM0)")
        raw_calibrate = params.get("calibrate", "False").strip()
        calibrate = bool_param(params, "calibrate", "False")
        if calibrate and raw_calibrate != "True":
            # upstream compares with "True" exactly and would silently skip this
            self.log("warn", f"calibrate = {raw_calibrate!r}: calibrating; note that upstream's "
                             "driver only calibrates for exactly 'True' and skips any other "
                             "spelling without a word")
        elif not calibrate and raw_calibrate not in ("False",):
            self.log("info", f"calibrate = {raw_calibrate!r}: not calibrating")
        sequence = check_calib_sequence(params.get("calib_sequence", "0012345").strip())
        self.velocity_mode = bool_param(params, "velocity_control_enabled", "True")
        self.model = model
        self.port = port
        self._settings = {
            "calibrate": calibrate,
            "calib_sequence": sequence,
            "baud": int_param(params, "baud_rate", DEFAULT_BAUD, 1),
            "reply_timeout_s": float_param(params, "reply_timeout_s", 0.1, 0.001),
            "handshake_timeout_s": float_param(params, "handshake_timeout_s", 2.0, 0.01),
            "handshake_retries": int_param(params, "handshake_retries", 0, 0),
            "retry_interval_s": float_param(params, "handshake_retry_interval_s", 1.0, 0.0),
            "calibration_timeout_s": float_param(params, "calibration_timeout_s", 360.0, 1.0),
            # s of late replies that are only held cycles; a line quiet for longer is an error
            "line_timeout_s": float_param(params, "line_timeout_s", 0.5, 0.0),
            # 1/s; 0 sends the controller's velocity as it is, as upstream does
            "position_gain": float_param(params, "velocity_position_gain", 2.0, 0.0),
        }

    def _build_interfaces(self, info: HardwareInfo) -> None:
        if len(info.joints) != JOINT_COUNT:
            raise ParameterProblem(f"the AR4 arm has {JOINT_COUNT} joints; <ros2_control "
                                   f"name='{info.name}'> lists {len(info.joints)}")
        self.joints = [j.name for j in info.joints]
        self.offsets_deg = []
        for joint in info.joints:
            raw = joint.parameters.get("position_offset")
            if raw is None:
                raise ParameterProblem(f"joint '{joint.name}' has no 'position_offset' param "
                                       "(degrees, from config/joint_offsets/<model>.yaml)")
            try:
                offset = float(raw)
            except ValueError:
                raise ParameterProblem(f"joint '{joint.name}' position_offset {raw!r} is not a "
                                       "number of degrees") from None
            if not math.isfinite(offset):
                raise ParameterProblem(f"joint '{joint.name}' position_offset {raw!r} is not "
                                       "finite")
            self.offsets_deg.append(offset)
            names = {c.name for c in joint.command_interfaces}
            missing = {HW_IF_POSITION, HW_IF_VELOCITY} - names
            if missing:
                raise ParameterProblem(f"joint '{joint.name}' lacks command interface(s) "
                                       f"{sorted(missing)}; the AR4 needs position and velocity")
        self._pos_state = [StateInterface(j, HW_IF_POSITION, 0.0) for j in self.joints]
        self._vel_state = [StateInterface(j, HW_IF_VELOCITY, 0.0) for j in self.joints]
        self._pos_cmd = [CommandInterface(j, HW_IF_POSITION) for j in self.joints]
        self._vel_cmd = [CommandInterface(j, HW_IF_VELOCITY) for j in self.joints]

    def joint_limits(self, info: HardwareInfo) -> tuple[dict[str, tuple[float, float]],
                                                         dict[str, float]]:
        """Return position limits (rad) and velocity limits (rad/s) per joint.

        Positions come from the command interfaces' min/max (the URDF limits, as the xacro puts
        them there), else from the URDF joints; velocities from the URDF `<limit velocity>`,
        else the firmware's 60 deg/s.
        """
        from ar4sim.control.hardware.component_parser import parse_joint_limits

        urdf = parse_joint_limits(info.original_xml) if info.original_xml else {}
        positions: dict[str, tuple[float, float]] = {}
        velocities: dict[str, float] = {}
        for joint in info.joints:
            pos_if = next(c for c in joint.command_interfaces if c.name == HW_IF_POSITION)
            described = urdf.get(joint.name)
            lo, hi = pos_if.min, pos_if.max
            if not (math.isfinite(lo) and math.isfinite(hi)) and described is not None:
                lo, hi = described.lower, described.upper
            if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
                raise ParameterProblem(f"joint '{joint.name}' has no position limits (position "
                                       "command interface min/max or URDF <limit>)")
            positions[joint.name] = (lo, hi)
            vel = described.velocity if described is not None else math.inf
            velocities[joint.name] = vel if math.isfinite(vel) and vel > 0 else (
                DEFAULT_VELOCITY_LIMIT)
        return positions, velocities

    def _make_guard(self, info: HardwareInfo) -> Any:
        from ar4sim.control.hardware.ar4.guard import Guard, GuardConfig

        config = GuardConfig.from_parameters(dict(info.hardware_parameters))
        positions, velocities = self.joint_limits(info)
        twin = self._make_twin(info, config)
        return Guard(config, list(self.joints), positions, velocities, twin, self.log)

    def _make_twin(self, info: HardwareInfo, config: Any) -> Any:
        """Return the self-collision twin of this very URDF (None with the guard off)."""
        if not config.enabled:
            return None
        from ar4sim.control.hardware.ar4.twin import CollisionTwin

        if not info.original_xml:
            return CollisionTwin.for_ar4(self.model, info.tf_prefix)
        from ar4sim.description.xacro import process_xacro
        from ar4sim.packages.index import get_package_share_directory

        # The SRDF's disabled pairs (links that touch by construction) for the same arm; the
        # gripper's pairs only when the URDF has the gripper.
        gripper = "true" if "gripper_jaw1_joint" in info.original_xml else "false"
        srdf = process_xacro(
            get_package_share_directory("annin_ar4_moveit_config") / "srdf" / "ar.srdf.xacro",
            {"name": self.model, "tf_prefix": info.tf_prefix, "include_gripper": gripper})
        return CollisionTwin(info.original_xml, list(self.joints), srdf)

    def _connect(self) -> None:
        s = self._settings
        attempts = 1 + s["handshake_retries"]
        last: LinkError | None = None
        for attempt in range(attempts):
            if attempt:
                self.log("info", f"handshake retry {attempt}/{attempts - 1} in "
                                 f"{s['retry_interval_s']:.1f} s")
                time.sleep(s["retry_interval_s"])
            try:
                if self.link is None:
                    self.link = self._link_factory(self.port, s["baud"], s["reply_timeout_s"],
                                                   self.log)
                self.log("info", f"Waiting for response from Teensy on port {self.port}")
                self.firmware_version = self.link.handshake(self.model, s["handshake_timeout_s"])
            except (LinkError, ReplyError) as exc:
                last = exc if isinstance(exc, LinkError) else LinkError(str(exc))
                self.log("warn", f"handshake with the Teensy on {self.port} failed: {exc}")
                if not self._worth_retrying(exc):
                    break
                continue
            self.log("info", f"Teensy on {self.port}: firmware {self.firmware_version}, model "
                             f"{self.model}")
            return
        assert last is not None
        raise last

    @staticmethod
    def _worth_retrying(exc: Exception) -> bool:
        # a wrong port or permissions do not fix themselves between tries; a slow board might
        text = str(exc)
        return not ("no such device" in text or "permission denied" in text)

    def _calibrate(self) -> None:
        assert self.link is not None
        sequence = self._settings["calib_sequence"]
        self.log("info", f"Sending calibration command: JC{sequence}")
        try:
            with self._io:
                counts = self.link.calibrate(sequence, self._settings["calibration_timeout_s"])
        except LinkError as exc:
            if self.model == "mk3" and "within" in str(exc):
                self.log("warn", "MK3 calibration timed out: at firmware 2.1.0 the MK3 homing "
                                 "speed is half the step rate of its doubled steps/deg, so a "
                                 "joint can miss the firmware's 20 s switch limit")
            raise
        self.calibration_counts = counts
        if self.link.warnings:
            self.log("warn", "calibration finished but a joint did not reach the rest pose: "
                             + "; ".join(self.link.warnings))
        self.guard.mark_calibrated(f"calibrated at start-up (JC{sequence}, counts {counts})")
        self.log("info", "calibration succeeded.")

    # interfaces -----------------------------------------------------------------------------
    def export_state_interfaces(self) -> list[StateInterface]:
        """Position (rad) and velocity (rad/s) of each joint, in `<joint>` order."""
        return [h for pair in zip(self._pos_state, self._vel_state, strict=True) for h in pair]

    def export_command_interfaces(self) -> list[CommandInterface]:
        """Position (rad) and velocity (rad/s) commands of each joint."""
        return [h for pair in zip(self._pos_cmd, self._vel_cmd, strict=True) for h in pair]

    # lifecycle ------------------------------------------------------------------------------
    def on_configure(self) -> CallbackReturn:
        """Reopen the link when a cleanup closed it (the Teensy keeps its calibration)."""
        if self.link is not None:
            return CallbackReturn.SUCCESS
        try:
            self._connect()
        except LinkError as exc:
            self._close()
            return self._fail(str(exc))
        return CallbackReturn.SUCCESS

    def on_activate(self) -> CallbackReturn:
        """Stop first, then reset the e-stop (RE), then hold where the arm is.

        Activation is the operator's act (start-up, or `reset_estop.sh`), so RE here is the
        explicit reset upstream documents; nothing else ever sends RE.
        """
        if self.link is None:
            return self._fail("on_activate: the Teensy link is not open")
        try:
            with self._io:
                self.link.move_velocity([0.0] * JOINT_COUNT)
                still_latched = self.link.reset_estop()
                if still_latched:
                    return self._fail("Cannot activate. Hardware E-stop state cannot be reset "
                                      "(the e-stop button is still pressed: release it, then "
                                      "activate again)")
                self._read_states()
        except (LinkError, ReplyError) as exc:
            return self._fail(f"on_activate: {exc}")
        if self.estopped:
            self.log("info", "e-stop reset by the operator; motion allowed again")
            self.guard.reset_after_operator()
        self.estopped = False
        self._replied()
        self._clear_commands()
        return CallbackReturn.SUCCESS

    def on_deactivate(self) -> CallbackReturn:
        """Stop the arm (upstream sends nothing and the last MV keeps running)."""
        self.guard.halt("hardware component deactivated")
        self._stop_quietly()
        self._clear_commands()
        return CallbackReturn.SUCCESS

    def on_error(self) -> CallbackReturn:
        """Stop the arm after a failed read/write; the link stays open for a later activate."""
        self.guard.halt(f"hardware error: {self.last_error}")
        self._stop_quietly()
        self._clear_commands()
        return CallbackReturn.SUCCESS

    def on_cleanup(self) -> CallbackReturn:
        """Stop and close the link."""
        self._stop_quietly()
        self._close()
        return CallbackReturn.SUCCESS

    def on_shutdown(self) -> CallbackReturn:
        """Stop and close the link."""
        self._stop_quietly()
        self._close()
        return CallbackReturn.SUCCESS

    def _close(self) -> None:
        if self.link is not None:
            self.link.close()
            self.link = None
        if self._exit_hook:
            atexit.unregister(self._stop_at_exit)
            self._exit_hook = False

    def _stop_at_exit(self) -> None:
        # The firmware has no watchdog: a process that ends mid-motion must not leave an MV on.
        self._stop_quietly()
        self._close()

    def _stop_quietly(self) -> bool:
        """Send MV zeros; return True when the Teensy acknowledged, never raise."""
        if self.link is None:
            return False
        try:
            with self._io:
                self.link.move_velocity([0.0] * JOINT_COUNT)
        except (LinkError, ReplyError, ValueError) as exc:
            self.log("error", f"could not stop the arm (MV zeros): {exc}")
            return False
        return True

    def _clear_commands(self) -> None:
        for handle in (*self._pos_cmd, *self._vel_cmd):
            handle.set_value(math.nan)

    # loop -----------------------------------------------------------------------------------
    def _read_states(self) -> None:
        assert self.link is not None
        positions = self.link.read_positions()
        velocities = self.link.read_velocities()
        rad = firmware_to_urdf_rad(positions, self.offsets_deg)
        for handle, value in zip(self._pos_state, rad, strict=True):
            handle.set_value(value)
        for handle, value in zip(self._vel_state, velocities, strict=True):
            handle.set_value(deg_to_rad(value))
        self._measured_rad = rad

    def read(self, time_s: float, period_s: float) -> ReturnType:
        """JP then JV; ERROR (after stopping the arm) when the Teensy does not answer sanely."""
        if self.link is None:
            return self._loop_error("read: the Teensy link is closed")
        try:
            with self._io:
                self._read_states()
        except LinkTimeout as exc:
            return self._late(f"read: {exc}")
        except (LinkError, ReplyError) as exc:
            return self._loop_error(f"read: {exc}")
        self._replied()
        return ReturnType.OK

    def _late(self, message: str) -> ReturnType:
        """Hold the arm this cycle after a late reply; too many in a row are an error.

        A late reply on a busy computer is not a dead line, but a missed cycle is a stop (spec
        §5 row 3): the next write sends MV zeros whatever the controllers ask.
        """
        quiet_s = self._late_for()
        limit = self._settings["line_timeout_s"]
        if quiet_s >= limit:
            return self._loop_error(f"{message}: the Teensy has not answered for "
                                    f"{quiet_s:.2f} s (line_timeout_s {limit}); "
                                    f"{self._missed} late replies in a row")
        self.log("warn", f"{message}; arm held this cycle (late reply {self._missed}; an error "
                         f"once the line is quiet for {limit} s)")
        self._hold_once = True
        return ReturnType.OK

    def write(self, time_s: float, period_s: float) -> ReturnType:
        """Pass the commands through the guard and send MV (or MT); ERROR on e-stop or fault."""
        if self.link is None:
            return self._loop_error("write: the Teensy link is closed")
        position_cmd = [h.get_value() for h in self._pos_cmd]
        velocity_cmd = [h.get_value() for h in self._vel_cmd]
        # NaN from here on means "not commanded since this write" (the watchdog's input)
        self._clear_commands()
        measured = list(self._measured_rad) or [h.get_value() for h in self._pos_state]
        gain = self._settings["position_gain"]
        if self.velocity_mode and gain > 0.0:
            # The trajectory controller sends its trajectory's velocity with no feedback (it has
            # both interfaces, so its PID is off): the arm lags on every speed-up and a goal can
            # end outside its 0.02 rad tolerance for ever (goal_time 0). Closing the loop on the
            # position it also commands lets the arm settle onto the goal.
            velocity_cmd = [v + gain * (p - q) if math.isfinite(v) and math.isfinite(p) else v
                            for v, p, q in zip(velocity_cmd, position_cmd, measured, strict=True)]
        decision = self.guard.check(time_s, measured, position_cmd, velocity_cmd,
                                    self.velocity_mode)
        hold, self._hold_once = self._hold_once, False
        try:
            with self._io:
                if hold or decision.stop or decision.velocity_deg is not None:
                    degps = ([0.0] * JOINT_COUNT
                             if hold or decision.stop or decision.velocity_deg is None
                             else [0.0 if math.isnan(v) else v for v in decision.velocity_deg])
                    latched = self.link.move_velocity(degps)
                else:
                    targets = [m if math.isnan(p) else p
                               for p, m in zip(decision.position_rad, measured, strict=True)]
                    latched = self.link.move_position(urdf_rad_to_firmware(targets,
                                                                           self.offsets_deg))
        except LinkTimeout as exc:
            return self._late(f"write: {exc}")
        except (LinkError, ReplyError, ValueError) as exc:
            return self._loop_error(f"write: {exc}")
        if latched:
            if not self.estopped:
                self.guard.on_estop()
                # Upstream's words, then what does it here (there is no reset_estop.sh).
                self.log("warn", f"Hardware in EStop state. To reset the EStop reactivate the "
                                 f"hardware component: release the button, then `ar4sim control "
                                 f"set_hardware_component_state {self.name} active` and `ar4sim "
                                 f"control switch_controllers --activate "
                                 f"joint_trajectory_controller joint_state_broadcaster`.")
            self.estopped = True
            self.last_error = "e-stop pressed"
            return ReturnType.ERROR
        return ReturnType.OK

    def _loop_error(self, message: str) -> ReturnType:
        self.last_error = message
        self.log("error", f"{message}; stopping the arm")
        self._stop_quietly()
        return ReturnType.ERROR

    # inspection -----------------------------------------------------------------------------
    def measured_degrees(self) -> list[float]:
        """Return the last read positions in URDF degrees (for logs and tests)."""
        return [rad_to_deg(r) for r in self._measured_rad]


__all__ = ["ARHardwareInterface", "PLUGIN_NAME", "ParameterProblem", "check_calib_sequence"]
