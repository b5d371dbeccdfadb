"""The Teensy sketch `AR4_teensy.ino` 2.1.0 as a state machine: one line in, its reply lines out.

Behaviour follows spec ar4-driver §1-2: silence for unknown commands and before a model is set,
`println` replies ending in CRLF and `printf` ones (DB, ER: panic) in LF, two-line replies, the
latched e-stop, the JC homing routine with its time limits, and AccelStepper motion at 60 °/s and
30 °/s². Time is firmware time, advanced in 1 ms steps from the wall clock times `time_scale`.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Sequence

from ar4sim.emulator.joints import VirtualJoint, c_int
from ar4sim.emulator.models import (
    CAL_DIR,
    ENC_DIR,
    JOINT_LETTERS,
    MAX_SPEED_DEG_S,
    MODELS,
    NUM_JOINTS,
    model_constants,
)
from ar4sim.emulator.options import EmulatorOptions
from ar4sim.emulator.wire import CRLF, LF, printf_f, six_decimals, substring, to_float

STEP_S = 0.001
"""Firmware time per integration step: 60 °/s moves under 0.1° (a few motor steps) per step."""
VELOCITY_WINDOW_S = 0.005
"""The sketch recomputes a joint's velocity estimate at most this often."""
SLOW_DEG_S = 5.0
"""Below this commanded speed the sketch reports the commanded speed instead of encoder Δ/Δt."""
MT_MAX_DEG = 380.0
"""MT values above this trip `ER: panic … out of range` (only this one side is checked)."""

# Calibration time limits and pauses of the sketch (firmware seconds).
AWAY_MIN_S = 4.0
AWAY_MAX_S = 10.0
TO_SWITCH_MAX_S = 20.0
PAUSE_S = 1.0
REST_MAX_S = 12.0
REST_TOLERANCE_STEPS = 5

Log = Callable[[str], None]


class _Closed(Exception):
    """The emulator closed while a blocking command ran."""


class TeensyFirmware:
    """The emulated Teensy: feed it complete lines; it moves the joints and returns reply text."""

    def __init__(self, options: EmulatorOptions, log: Log) -> None:
        self.options = options
        self.version = options.firmware_version
        self._log = log
        self._lock = threading.RLock()
        self._closed = threading.Event()
        self.model = ""
        self._build_joints(options.model, options.power_up_deg)
        self.estop_button_held = False
        self.estop_latched = False
        self.calibrated_joints: set[int] = set()
        self.calibrating = False
        self.fw_time_s = 0.0
        self._last_wall_s = time.monotonic()
        # Where a running JC started, in wall and firmware time, to keep it paced.
        self._cal_wall_s = 0.0
        self._cal_fw_start_s = 0.0
        self._reset_velocity_estimates()

    def _build_joints(self, model: str, pose_deg: Sequence[float] | None) -> None:
        """Make the six joints of `model` standing at `pose_deg` (firmware °; None: at rest)."""
        constants = model_constants(model, self.options.calibration_speed)
        if pose_deg is None:
            pose = [constants.rest_deg(i) for i in range(NUM_JOINTS)]
        else:
            pose = [float(v) for v in pose_deg]
        self.constants = constants
        self.joints = [VirtualJoint(i, constants, pose[i]) for i in range(NUM_JOINTS)]

    def _reset_velocity_estimates(self) -> None:
        steps = [j.motor_steps() for j in self.joints]
        self._last_steps = list(steps)
        self._last_calc_s = [self.fw_time_s] * NUM_JOINTS
        self._velocity_deg_s = [0.0] * NUM_JOINTS

    # -- clock -----------------------------------------------------------------------------------
    def advance(self) -> None:
        """Run the motors up to now (wall clock × time_scale); JC drives them itself."""
        with self._lock:
            now = time.monotonic()
            due = (now - self._last_wall_s) * self.options.time_scale
            self._last_wall_s = now
            if self.calibrating:
                return
            while due > 1e-9:
                dt = min(STEP_S, due)
                due -= dt
                before = [j.position_steps for j in self.joints]
                if not self.estop_latched:
                    for joint in self.joints:
                        if not joint.at_rest():
                            joint.run(dt)
                self.fw_time_s += dt
                if self.model:
                    self._update_velocities(before, self.fw_time_s - dt)

    def _update_velocities(self, before: list[float], start_s: float) -> None:
        """Update the velocity estimates as the sketch's `updateMotorVelocities` does.

        The sketch polls every few microseconds: once 5 ms have passed since its last estimate,
        the next motor step sets the new one, so both ends of its Δt lie on step edges. Within
        an integration step the motion is linear, which gives the time of that step edge.
        """
        end_s = self.fw_time_s
        for i, joint in enumerate(self.joints):
            commanded = joint.speed_steps_s / joint.steps_per_deg
            p0, p1 = before[i], joint.position_steps
            due_s = self._last_calc_s[i] + VELOCITY_WINDOW_S
            if end_s < due_s - 1e-12:
                continue
            if p0 == p1:
                if abs(commanded) < SLOW_DEG_S and joint.speed_steps_s == 0.0:
                    self._velocity_deg_s[i] = 0.0
                continue
            from_s = max(start_s, due_s)
            from_p = p0 + (p1 - p0) * (from_s - start_s) / (end_s - start_s)
            # The motor's whole step changes at each half-step position.
            if p1 > p0:
                edge = math.floor(from_p + 0.5) + 0.5
                if edge > p1:
                    continue
                after_edge = round(edge + 0.25)
            else:
                edge = math.ceil(from_p - 0.5) - 0.5
                if edge < p1:
                    continue
                after_edge = round(edge - 0.25)
            edge_s = start_s + (edge - p0) / (p1 - p0) * (end_s - start_s)
            steps = joint.motor_steps_at(after_edge)
            if abs(commanded) < SLOW_DEG_S:
                self._velocity_deg_s[i] = commanded
            else:
                span = edge_s - self._last_calc_s[i]
                self._velocity_deg_s[i] = (
                    ENC_DIR[i] * (steps - self._last_steps[i]) / joint.steps_per_deg / span
                )
            self._last_steps[i] = steps
            self._last_calc_s[i] = edge_s

    def close(self) -> None:
        """Make a running calibration give up at once (the emulator is closing)."""
        self._closed.set()

    # -- observation (thread-safe) ------------------------------------------------------------
    def joint_degrees(self) -> list[float]:
        """Return the six angles JP would report now (firmware frame, °)."""
        self.advance()
        with self._lock:
            return [j.degrees() for j in self.joints]

    def true_degrees(self) -> list[float]:
        """Return where the six joints physically are (firmware frame, °), known or not."""
        self.advance()
        with self._lock:
            return [j.true_deg() for j in self.joints]

    def press_estop(self) -> None:
        """Hold the e-stop button down: the firmware latches and issues no more steps."""
        self.advance()
        with self._lock:
            self.estop_button_held = True
            self.estop_latched = True

    def release_estop(self) -> None:
        """Let the button up; the latch stays until an RE command."""
        with self._lock:
            self.estop_button_held = False

    # -- commands --------------------------------------------------------------------------------
    def handle_line(self, line: str) -> str:
        """Act on one received line (ending in a newline); return the bytes to send, "" for none."""
        self.advance()
        with self._lock:
            function = line[:2]
            if function == "ST":
                return self._st(line)
            if not self.model:
                # Any other command before a model is set: the sketch resets its loop silently.
                return ""
            if function == "MT":
                self._clear_speed_counters()
                return self._mt(line) + f"ES{int(self.estop_latched)}{CRLF}"
            if function == "MV":
                self._clear_speed_counters()
                return self._mv(line) + f"ES{int(self.estop_latched)}{CRLF}"
            if function == "JP":
                values = "".join(
                    f"{JOINT_LETTERS[i]}{six_decimals(j.degrees())}"
                    for i, j in enumerate(self.joints)
                )
                return f"JP{values}{CRLF}"
            if function == "JV":
                values = "".join(
                    f"{JOINT_LETTERS[i]}{six_decimals(v)}"
                    for i, v in enumerate(self._velocity_deg_s)
                )
                return f"JV{values}{CRLF}"
            if function == "RE":
                if not self.estop_button_held:
                    for joint in self.joints:
                        joint.stop()
                    self.estop_latched = False
                return f"ES{int(self.estop_latched)}{CRLF}"
        if function == "JC":
            return self._jc(line)
        return ""

    def _st(self, line: str) -> str:
        index_a = line.find("A")
        index_b = line.find("B")
        driver_version = substring(line, index_a + 1, index_b)
        model = substring(line, index_b + 1, len(line) - 1)
        version_ok = driver_version == self.version
        model_ok = model in MODELS
        if model_ok:
            if model != self.constants.name:
                self._log(
                    f"the driver set model {model} on an emulated {self.constants.name}: "
                    f"the emulated arm now follows {model}'s constants"
                )
                counts = [j.encoder() for j in self.joints]
                self._build_joints(model, [j.true_deg() for j in self.joints])
                # The encoders keep the counts they had: only the sketch's scale changed.
                for joint, count in zip(self.joints, counts, strict=True):
                    joint.write_encoder(count)
                self._reset_velocity_estimates()
            self.model = model
            for joint in self.joints:
                joint.reset_stepper()
        return (
            f"STA{int(version_ok)}B{self.version}C{int(model_ok)}D{self.model}{CRLF}"
        )

    def _clear_speed_counters(self) -> None:
        for i, joint in enumerate(self.joints):
            if joint.speed_steps_s == 0.0:
                self._last_calc_s[i] = self.fw_time_s

    @staticmethod
    def _parse(line: str, values: list[float]) -> str:
        """Fill `values` per joint letter as ParseMessage does; return an ER line for a missing one.

        Each letter's first occurrence anywhere in the line starts its number, which runs to the
        next letter's first occurrence (A…E) or to the end (F).
        """
        for i, letter in enumerate(JOINT_LETTERS):
            start = line.find(letter)
            if start < 0:
                return f"ER: panic, missing joint {letter}{LF}"
            end = line.find(JOINT_LETTERS[i + 1]) if i + 1 < NUM_JOINTS else -1
            span = substring(line, start + 1, end) if end >= 0 else substring(line, start + 1)
            values[i] = to_float(span)
        return ""

    def _mv(self, line: str) -> str:
        # The sketch leaves missing values uninitialised; the emulator reads them as 0 (stop).
        velocities = [0.0] * NUM_JOINTS
        out = self._parse(line, velocities)
        for i, joint in enumerate(self.joints):
            value = velocities[i]
            if abs(value) > MAX_SPEED_DEG_S:
                out += (
                    f"DB: joint {JOINT_LETTERS[i]} speed {printf_f(value)} > "
                    f"{printf_f(MAX_SPEED_DEG_S)}, clipping.{LF}"
                )
                value = math.copysign(MAX_SPEED_DEG_S, value)
            if math.isnan(value):
                self._log(f"MV gave joint {JOINT_LETTERS[i]} NaN: the emulator stops it "
                          "(the firmware's behaviour is undefined)")
            joint.set_velocity(value * joint.steps_per_deg)
        return out

    def _mt(self, line: str) -> str:
        targets = [0.0] * NUM_JOINTS
        out = self._parse(line, targets)
        for i, value in enumerate(targets):
            if value > MT_MAX_DEG:
                return (
                    out + f"ER: panic, joint {JOINT_LETTERS[i]} value {printf_f(value)} "
                    f"out of range{LF}"
                )
        current = [j.motor_steps() for j in self.joints]
        for i, joint in enumerate(self.joints):
            wanted = c_int(targets[i] * joint.steps_per_deg * ENC_DIR[i])
            joint.max_speed_steps_s = MAX_SPEED_DEG_S * joint.steps_per_deg
            difference = wanted - current[i]
            if abs(difference) > 2:
                joint.move_by(difference * ENC_DIR[i])
        return out

    # -- calibration -----------------------------------------------------------------------------
    def _jc(self, line: str) -> str:
        """Run a JC: block, home the groups in order, then return the reply (and any WN line)."""
        with self._lock:
            self.calibrating = True
            self._cal_wall_s = time.monotonic()
            self._cal_fw_start_s = self.fw_time_s
        out = ""
        try:
            out, ok = self._calibrate(substring(line, 2, 9))
            if not ok:
                with self._lock:
                    for joint in self.joints:
                        joint.stop()
        except _Closed:
            return ""
        finally:
            with self._lock:
                self.calibrating = False
                self._last_wall_s = time.monotonic()
        return out

    def _calibrate(self, sequence: str) -> tuple[str, bool]:
        if len(sequence) != 7:
            return f"ER: Invalid sequence length.{CRLF}", False
        digits = [ord(c) - ord("0") for c in sequence]
        joint_digits = digits[1:]
        if digits[0] == 0:
            groups = [joint_digits]
        elif digits[0] == 1:
            groups = [joint_digits[:3], joint_digits[3:]]
        elif digits[0] == 2:
            groups = [joint_digits[:2], joint_digits[2:4], joint_digits[4:]]
        elif digits[0] == 3:
            groups = [[d] for d in joint_digits]
        else:
            return f"ER: Invalid calibration sequence.{CRLF}", False
        # A digit outside 0-5 indexes past the sketch's arrays (undefined); here it names no joint.
        members = [sorted({d for d in group if 0 <= d < NUM_JOINTS}) for group in groups]
        raw_counts = [0] * NUM_JOINTS  # never-homed joints report uninitialised memory upstream
        out = ""
        for group in members:
            text, ok = self._home_group(group, raw_counts)
            out += text
            if not ok:
                return out, False
        values = "".join(f"{JOINT_LETTERS[i]}{raw_counts[i]}" for i in range(NUM_JOINTS))
        return out + f"JC{values}{CRLF}", True

    def _home_group(self, group: list[int], raw_counts: list[int]) -> tuple[str, bool]:
        with self._lock:
            pressed = [i for i in group if self.joints[i].switch_pressed()]
        if pressed and not self._move_away(pressed):
            return f"ER: Failed to move away from limit switches at the start.{CRLF}", False
        if not self._move_to_switches(group):
            return f"ER: Failed to move to limit switches.{CRLF}", False
        with self._lock:
            for i in group:
                raw_counts[i] = self.joints[i].encoder()
                self.joints[i].write_encoder(self.constants.switch_counts(i))
                self.calibrated_joints.add(i)
        if not self._move_away(group):
            return f"ER: Failed to move away from limit switches.{CRLF}", False
        return self._return_to_rest(group), True

    def _tick(self) -> None:
        """Advance firmware time by one step, keeping pace with the wall clock × the scale."""
        with self._lock:
            self.fw_time_s += STEP_S
            elapsed_fw = self.fw_time_s - self._cal_fw_start_s
        scale = self.options.calibration_time_scale * self.options.time_scale
        lag = self._cal_wall_s + elapsed_fw / scale - time.monotonic()
        if lag > 0.002:
            if self._closed.wait(lag):
                raise _Closed
        elif self._closed.is_set():
            raise _Closed

    def _pause(self, seconds: float) -> None:
        """Wait `seconds` of firmware time (`delay`): nothing runs, so no step is simulated."""
        with self._lock:
            self.fw_time_s += seconds - STEP_S
        self._tick()

    def _update_switches(self) -> None:
        for joint in self.joints:
            joint.update_switch(self.fw_time_s)

    def _move_to_switches(self, group: list[int]) -> bool:
        with self._lock:
            for i in group:
                joint = self.joints[i]
                joint.set_constant_speed(self.constants.cal_speed_steps_s[i] * CAL_DIR[i])
            start = self.fw_time_s
        remaining = set(group)
        while True:
            with self._lock:
                self._update_switches()
                for i in sorted(remaining):
                    joint = self.joints[i]
                    if joint.switch_pressed():
                        joint.set_constant_speed(0.0)
                        remaining.discard(i)
                    elif not self.estop_latched:
                        joint.run_speed(STEP_S)
                if not remaining:
                    break
                if self.fw_time_s - start > TO_SWITCH_MAX_S:
                    return False
            self._tick()
        self._pause(PAUSE_S)
        return True

    def _move_away(self, group: list[int]) -> bool:
        with self._lock:
            for i in group:
                speed = -self.constants.cal_speed_steps_s[i] * CAL_DIR[i]
                self.joints[i].set_constant_speed(speed)
            start = self.fw_time_s
        while True:
            with self._lock:
                self._update_switches()
                active = any(self.joints[i].switch_pressed() for i in group)
                if not self.estop_latched:
                    for i in group:
                        self.joints[i].run_speed(STEP_S)
                if not active and self.fw_time_s - start >= AWAY_MIN_S:
                    break
                if self.fw_time_s - start > AWAY_MAX_S:
                    return False
            self._tick()
        with self._lock:
            for joint in self.joints:
                joint.set_constant_speed(0.0)
        self._pause(PAUSE_S)
        return True

    def _return_to_rest(self, group: list[int]) -> str:
        rest = self.constants.rest_motor_steps
        with self._lock:
            start = self.fw_time_s
            for joint in self.joints:
                joint.max_speed_steps_s = MAX_SPEED_DEG_S * joint.steps_per_deg
        while True:
            with self._lock:
                current = [
                    self.joints[i].motor_steps() if i in group else rest[i]
                    for i in range(NUM_JOINTS)
                ]
                if all(abs(rest[i] - current[i]) <= REST_TOLERANCE_STEPS for i in group):
                    return ""
                if self.fw_time_s - start > REST_MAX_S:
                    return f"WN: Failed to return to original position post calibration.{CRLF}"
                for i in group:
                    difference = rest[i] - current[i]
                    if abs(difference) > 2:
                        self.joints[i].move_by(difference * ENC_DIR[i])
                # Every stepper runs, as the sketch's safeRun loop does: joints of earlier groups,
                # which left this phase within 5 steps of rest, finish their approach here.
                if not self.estop_latched:
                    for joint in self.joints:
                        joint.run(STEP_S)
            self._tick()
