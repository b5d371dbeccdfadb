"""`annin_ar4_driver/ARServoGripperHWInterface`: the AR4 servo gripper on its Arduino Nano.

Jaw travel (m) maps linearly to servo degrees between the closed and open ends: the ends in
metres are the URDF limits of the jaw joint, the angles come from `config/gripper_driver.yaml`.
Unlike upstream, a command is clamped to the jaw's travel before mapping (the Servo library would
misread a wild angle), the jaw joint is found with its tf_prefix, and the command buffer starts
empty (NaN) so the gripper holds where it is at start instead of snapping shut; the state is the
last commanded angle as the board reports it (`SP0`), not a measurement.
"""

from __future__ import annotations

import math
import time
from collections import deque
from typing import Any

from ar4sim.control.hardware.ar4.conversions import GripperMapping
from ar4sim.control.hardware.ar4.nano_link import NanoLink
from ar4sim.control.hardware.ar4.serial_component import (
    ParameterProblem,
    SerialComponent,
    float_param,
    int_param,
)
from ar4sim.control.hardware.ar4.teensy_link import DEFAULT_BAUD, LinkError, LinkTimeout
from ar4sim.control.hardware.info import HardwareInfo
from ar4sim.control.interfaces import (
    HW_IF_POSITION,
    HW_IF_VELOCITY,
    CommandInterface,
    StateInterface,
)
from ar4sim.control.return_type import CallbackReturn, ReturnType

PLUGIN_NAME = "annin_ar4_driver/ARServoGripperHWInterface"
JAW_JOINT = "gripper_jaw1_joint"
DEFAULT_TRAVEL_M = (0.0, 0.014)
ACS712_PARTS = (5, 20, 30)  # amperes; the board knows these three sensitivities


class OvercurrentProtection:
    """Back the jaws off while the servo draws too much for too long (upstream's thresholds).

    Each read adds a sample; over a 2 s window, more than 75 % of samples above 2 A enters the
    over-current state and 60 % or less leaves it. In that state each write opens the jaws by
    another 0.02 mm from the command that was current, and the backed-off position stands until
    a more open command arrives.
    """

    THRESHOLD_A = 2.0
    WINDOW_S = 2.0
    ENTER = 0.75
    LEAVE = 0.60
    STEP_M = 0.00002

    def __init__(self, log: Any) -> None:
        self.log = log
        self.samples: deque[tuple[float, bool]] = deque()
        self.active = False
        self.adjustment_m = 0.0
        self.remembered_m: float | None = None
        self._last_warn = -math.inf

    def sample(self, time_s: float, current_a: float) -> None:
        """Add one current reading taken at `time_s`."""
        self.samples.append((time_s, current_a > self.THRESHOLD_A))
        while self.samples and self.samples[0][0] < time_s - self.WINDOW_S:
            self.samples.popleft()
        high = sum(1 for _, h in self.samples if h) / len(self.samples)
        if not self.active and high > self.ENTER:
            self.active = True
            self.adjustment_m = 0.0
        elif self.active and high <= self.LEAVE:
            self.active = False
            self.log("info", f"Current levels normalized: {current_a:.2f} A, "
                             f"{high * 100:.0f}% of samples high")
        if self.active and time_s - self._last_warn >= 1.0:
            self._last_warn = time_s
            self.log("warn", f"Gripper current ({current_a:.2f} A) exceeded {self.THRESHOLD_A} A "
                             f"for {high * 100:.0f}% of time in the last {self.WINDOW_S} seconds")

    def adjust(self, command_m: float) -> float:
        """Return the position to send for `command_m` (unclamped)."""
        if self.active:
            self.adjustment_m += self.STEP_M
            self.remembered_m = command_m
        if self.remembered_m is not None and (self.active or command_m <= self.remembered_m):
            return self.remembered_m + self.adjustment_m
        self.remembered_m = None
        self.adjustment_m = 0.0
        return command_m


class ARServoGripperHWInterface(SerialComponent):
    """Jaw 1 commanded in position (m); jaw 2 reports the same travel (its mimic)."""

    def __init__(self, link_factory: Any = None) -> None:
        super().__init__()
        self._link_factory = link_factory or NanoLink.open
        self.link: NanoLink | None = None
        self.mapping = GripperMapping(*DEFAULT_TRAVEL_M, 0, 35)
        self.protection: OvercurrentProtection | None = None
        self.acs712 = 5
        self.port = ""
        self.last_angle: int | None = None
        self._boot_wait_s = 2.0
        self._reply_timeout_s = 0.1
        self._baud = DEFAULT_BAUD
        self._line_timeout_s = 0.5
        self._states: list[tuple[StateInterface, StateInterface, float]] = []
        self._command: CommandInterface | None = None

    def on_init(self, info: HardwareInfo) -> CallbackReturn:
        """Read the parameters and the jaw's travel, open the Nano and check its version."""
        super().on_init(info)
        try:
            self._read_parameters(info)
        except (ParameterProblem, ValueError) as exc:
            return self._fail(f"{info.name}: {exc}")
        try:
            self.link = self._link_factory(self.port, self._baud, self._reply_timeout_s, self.log)
            if self._boot_wait_s > 0.0:
                # opening the port resets a Nano; its bootloader swallows what comes meanwhile
                time.sleep(self._boot_wait_s)
            version = self.link.handshake()
        except LinkError as exc:
            self._close()
            return self._fail(str(exc))
        self.log("info", f"Nano gripper on {self.port}: firmware {version}")
        return CallbackReturn.SUCCESS

    def _read_parameters(self, info: HardwareInfo) -> None:
        params = dict(info.hardware_parameters)
        self.port = params.get("serial_port", "").strip()
        if not self.port:
            raise ParameterProblem("hardware parameter 'serial_port' is missing (the Nano's "
                                   "device, e.g. /dev/ttyUSB0)")
        for required in ("closed_servo_angle", "open_servo_angle"):
            if not params.get(required, "").strip():
                raise ParameterProblem(f"hardware parameter '{required}' is missing (degrees, "
                                       "config/gripper_driver.yaml)")
        closed = int_param(params, "closed_servo_angle", 0, 0)
        opened = int_param(params, "open_servo_angle", 35, 0)
        if opened > 180:
            raise ParameterProblem(f"open_servo_angle {opened} is above the servo's 180 degrees")
        protect = params.get("use_overcurrent_protection", "false").strip().lower()
        if protect not in ("true", "false"):
            raise ParameterProblem(f"hardware parameter 'use_overcurrent_protection' = "
                                   f"{protect!r}; valid: true, false")
        self.acs712 = int_param(params, "ACS712_version_current", 5, 0)
        if self.acs712 not in ACS712_PARTS:
            raise ParameterProblem(f"hardware parameter 'ACS712_version_current' = {self.acs712};"
                                   " valid: " + ", ".join(str(a) for a in ACS712_PARTS))
        self.protection = OvercurrentProtection(self.log) if protect == "true" else None
        self._boot_wait_s = float_param(params, "boot_wait_s", 2.0, 0.0)
        self._reply_timeout_s = float_param(params, "reply_timeout_s", 0.1, 0.001)
        self._baud = int_param(params, "baud_rate", DEFAULT_BAUD, 1)
        self._line_timeout_s = float_param(params, "line_timeout_s", 0.5, 0.0)
        jaw = self._jaw_joint(info)
        closed_m, open_m = self._travel(info, jaw)
        self.mapping = GripperMapping(closed_m, open_m, closed, opened)
        self._command = CommandInterface(jaw, HW_IF_POSITION)
        self._states = []
        for joint in info.joints:
            multiplier = 1.0
            for mimic in info.mimic_joints:
                if info.joints[mimic.joint_index].name == joint.name:
                    multiplier = mimic.multiplier
            self._states.append((StateInterface(joint.name, HW_IF_POSITION, 0.0),
                                 StateInterface(joint.name, HW_IF_VELOCITY, 0.0), multiplier))

    @staticmethod
    def _jaw_joint(info: HardwareInfo) -> str:
        for joint in info.joints:
            if joint.name.endswith(JAW_JOINT) and any(
                c.name == HW_IF_POSITION for c in joint.command_interfaces
            ):
                return joint.name
        names = ", ".join(j.name for j in info.joints) or "(none)"
        raise ParameterProblem(f"no '<tf_prefix>{JAW_JOINT}' with a position command interface "
                               f"in <ros2_control name='{info.name}'>; its joints: {names}")

    @staticmethod
    def _travel(info: HardwareInfo, jaw: str) -> tuple[float, float]:
        if not info.original_xml:
            return DEFAULT_TRAVEL_M
        from ar4sim.control.hardware.component_parser import parse_joint_limits

        limits = parse_joint_limits(info.original_xml).get(jaw)
        if limits is None or not limits.has_position_limits:
            raise ParameterProblem(f"the URDF has no <limit lower upper> for '{jaw}'")
        return limits.lower, limits.upper

    def export_state_interfaces(self) -> list[StateInterface]:
        """Position (m) and velocity (always 0) of each jaw."""
        return [h for pos, vel, _ in self._states for h in (pos, vel)]

    def export_command_interfaces(self) -> list[CommandInterface]:
        """Jaw 1's position command (m)."""
        return [self._command] if self._command is not None else []

    # lifecycle ------------------------------------------------------------------------------
    def on_activate(self) -> CallbackReturn:
        """Tell the board its current sensor (with protection), then read where the servo is."""
        if self.link is None:
            return self._fail("on_activate: the Nano link is not open")
        try:
            with self._io:
                if self.protection is not None:
                    self.link.set_current_sensor(self.acs712)
                self._read_angle()
        except LinkError as exc:
            return self._fail(f"on_activate: {exc}")
        self._replied()
        if self._command is not None:
            self._command.set_value(math.nan)
        return CallbackReturn.SUCCESS

    def on_cleanup(self) -> CallbackReturn:
        """Close the link."""
        self._close()
        return CallbackReturn.SUCCESS

    def on_shutdown(self) -> CallbackReturn:
        """Close the link."""
        self._close()
        return CallbackReturn.SUCCESS

    def on_configure(self) -> CallbackReturn:
        """Reopen the link after a cleanup."""
        if self.link is not None:
            return CallbackReturn.SUCCESS
        try:
            self.link = self._link_factory(self.port, self._baud, self._reply_timeout_s, self.log)
            time.sleep(self._boot_wait_s)
            self.link.handshake()
        except LinkError as exc:
            self._close()
            return self._fail(str(exc))
        return CallbackReturn.SUCCESS

    def _close(self) -> None:
        if self.link is not None:
            self.link.close()
            self.link = None

    # loop -----------------------------------------------------------------------------------
    def _read_angle(self) -> None:
        assert self.link is not None
        angle = self.link.servo_angle()
        self.last_angle = angle
        position = self.mapping.to_position(angle)
        for pos, vel, multiplier in self._states:
            pos.set_value(position * multiplier)
            vel.set_value(0.0)

    def read(self, time_s: float, period_s: float) -> ReturnType:
        """SP0 (and CR with protection); ERROR when the Nano does not answer sanely."""
        if self.link is None:
            return self._loop_error("read: the Nano link is closed")
        try:
            with self._io:
                self._read_angle()
                if self.protection is not None:
                    self.protection.sample(time_s, self.link.current())
        except LinkTimeout as exc:
            return self._late(f"read: {exc}")
        except LinkError as exc:
            return self._loop_error(f"read: {exc}")
        self._replied()
        return ReturnType.OK

    def _late(self, message: str) -> ReturnType:
        """Keep the last state after a late reply; a line quiet too long is an error."""
        quiet_s = self._late_for()
        if quiet_s >= self._line_timeout_s:
            return self._loop_error(f"{message}: the Nano has not answered for {quiet_s:.2f} s "
                                    f"(line_timeout_s {self._line_timeout_s})")
        self.log("warn", f"{message} (late reply {self._missed}; an error once the line is "
                         f"quiet for {self._line_timeout_s} s)")
        return ReturnType.OK

    def write(self, time_s: float, period_s: float) -> ReturnType:
        """Send the jaw command as a servo angle (`SV0P`); nothing when nobody commanded."""
        if self.link is None:
            return self._loop_error("write: the Nano link is closed")
        if self._command is None:
            return ReturnType.OK
        command = self._command.get_value()
        if math.isnan(command):
            return ReturnType.OK
        target = command
        if self.protection is not None:
            target = self.protection.adjust(command)
        clamped = self.mapping.clamp(target)
        if self.protection is not None and clamped != command:
            self.log("debug", f"Adjusted gripper position from {command:.5f} to {clamped:.5f}")
        angle = self.mapping.to_angle(clamped)
        try:
            with self._io:
                self.link.set_servo(angle)
        except LinkTimeout as exc:
            return self._late(f"write: {exc}")
        except (LinkError, ValueError) as exc:
            return self._loop_error(f"write: {exc}")
        return ReturnType.OK

    def _loop_error(self, message: str) -> ReturnType:
        self.last_error = message
        self.log("error", message)
        return ReturnType.ERROR


__all__ = ["ARServoGripperHWInterface", "OvercurrentProtection", "PLUGIN_NAME"]
