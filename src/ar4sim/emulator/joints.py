"""One virtual AR4 joint: a stepper motor driven like AccelStepper, its encoder and limit switch.

Positions are kept in motor steps along the firmware's joint direction (positive steps move the
joint toward larger firmware angles, spec §2.1) and measured from the firmware frame's zero, so
`true_deg` is where the joint physically is. The encoder only knows counts since power-up (or
since calibration wrote it), which is what makes an uncalibrated arm read all zeros.
"""

from __future__ import annotations

import math

from ar4sim.emulator.models import (
    CAL_DIR,
    ENC_DIR,
    MAX_ACCEL_DEG_S2,
    MAX_SPEED_DEG_S,
    ModelConstants,
    motor_steps_to_deg,
)

DEBOUNCE_S = 0.010
"""Bounce2's interval: a switch's state changes once its pin has been steady this long."""

_FAR_STEPS = 1e15
"""AccelStepper's `move(±LONG_MAX)`: a target the joint never reaches."""


def c_int(value: float) -> int:
    """Return a double converted to a 32-bit int as the Teensy's ARM core does: NaN 0, saturated."""
    if math.isnan(value):
        return 0
    if value >= 2**31 - 1:
        return 2**31 - 1
    if value <= -(2**31):
        return -(2**31)
    return int(value)


class VirtualJoint:
    """A joint's motor, encoder and limit switch, advanced in small steps of firmware time."""

    def __init__(self, index: int, constants: ModelConstants, start_deg: float) -> None:
        self.index = index
        self.constants = constants
        self.steps_per_deg = constants.steps_per_deg[index]
        self.enc_mult = constants.enc_mult[index]
        self.enc_dir = ENC_DIR[index]
        # The switch closes at this motor position, reached going in CAL_DIR.
        self._switch_steps = constants.switch_deg(index) * self.steps_per_deg
        self._switch_below = CAL_DIR[index] < 0
        self.position_steps = float(round(start_deg * self.steps_per_deg))
        self.speed_steps_s = 0.0
        self.target_steps = self.position_steps
        self.max_speed_steps_s = MAX_SPEED_DEG_S * self.steps_per_deg
        self.accel_steps_s2 = MAX_ACCEL_DEG_S2 * self.steps_per_deg
        # Power-up: the encoder reads 0 wherever the joint physically is.
        self._encoder_bias = -self.enc_dir * self._quadrature()
        self._switch_raw = self.switch_closed()
        self._switch_state = self._switch_raw
        self._switch_raw_since_s = -math.inf

    # -- measurement ---------------------------------------------------------------------------
    def steps(self) -> int:
        """Return the motor's whole-step position (a stepper moves in whole steps)."""
        return round(self.position_steps)

    def _quadrature(self) -> int:
        return math.floor(self.steps() * self.enc_mult)

    def encoder(self) -> int:
        """Return the encoder count the firmware reads (`encPos[i].read()`)."""
        return self.enc_dir * self._quadrature() + self._encoder_bias

    def motor_steps_at(self, steps: int) -> int:
        """Return the firmware's motor position were the motor at whole step `steps`."""
        counts = self.enc_dir * math.floor(steps * self.enc_mult) + self._encoder_bias
        return int(counts / self.enc_mult)

    def write_encoder(self, counts: int) -> None:
        """Overwrite the encoder count, as calibration does at the switch (`encPos[i].write`)."""
        self._encoder_bias = counts - self.enc_dir * self._quadrature()

    def motor_steps(self) -> int:
        """Return encoder ÷ ENC_MULT truncated toward zero: the firmware's motor position."""
        return self.motor_steps_at(self.steps())

    def degrees(self) -> float:
        """Return the joint angle the firmware reports in JP (firmware frame, °)."""
        return motor_steps_to_deg(self.motor_steps(), self.steps_per_deg, self.index)

    def true_deg(self) -> float:
        """Return where the joint physically is, in the firmware frame (°)."""
        return self.position_steps / self.steps_per_deg

    def switch_closed(self) -> bool:
        """Return the limit switch's pin: closed once the joint is at or past its switch."""
        if self._switch_below:
            return self.position_steps <= self._switch_steps
        return self.position_steps >= self._switch_steps

    def update_switch(self, now_s: float) -> None:
        """Debounce the switch (Bounce2 `update()`): follow the pin once steady for 10 ms."""
        raw = self.switch_closed()
        if raw != self._switch_raw:
            self._switch_raw = raw
            self._switch_raw_since_s = now_s
        if raw != self._switch_state and now_s - self._switch_raw_since_s >= DEBOUNCE_S:
            self._switch_state = raw

    def switch_pressed(self) -> bool:
        """Return the debounced switch state (`isPressed()`)."""
        return self._switch_state

    # -- commands (AccelStepper) -----------------------------------------------------------------
    def reset_stepper(self) -> None:
        """Re-create the stepper (ST): no motion pending, speed 0, the model's limits."""
        self.speed_steps_s = 0.0
        self.target_steps = self.position_steps
        self.max_speed_steps_s = MAX_SPEED_DEG_S * self.steps_per_deg

    def stop(self) -> None:
        """Drop pending motion and speed at once (RE, a zero MV, a failed calibration)."""
        self.speed_steps_s = 0.0
        self.target_steps = self.position_steps

    def move_by(self, delta_steps: int) -> None:
        """Aim `delta_steps` from the motor's position at full speed (`move`, as MT does)."""
        self.max_speed_steps_s = MAX_SPEED_DEG_S * self.steps_per_deg
        self.target_steps = float(self.steps() + delta_steps)

    def set_velocity(self, steps_s: float) -> None:
        """Run at `steps_s` until told otherwise (MV: max speed |v|, target far away)."""
        if steps_s == 0.0 or math.isnan(steps_s):
            self.stop()
            return
        self.max_speed_steps_s = abs(steps_s)
        self.target_steps = self.position_steps + math.copysign(_FAR_STEPS, steps_s)

    def set_constant_speed(self, steps_s: float) -> None:
        """Set the speed `runSpeed` steps at (calibration moves at constant speed)."""
        self.speed_steps_s = steps_s

    # -- motion ----------------------------------------------------------------------------------
    def at_rest(self) -> bool:
        """Return True when the motor neither moves nor has somewhere to go."""
        return self.speed_steps_s == 0.0 and self.target_steps == self.position_steps

    def run(self, dt_s: float) -> None:
        """Advance `dt_s` along AccelStepper's trapezoid toward the target (`run()`).

        Speed rises at the acceleration up to the max speed, a lower max speed applies at once,
        the joint slows so that it stops on the target, and a target behind it makes it brake
        through zero first.
        """
        to_go = self.target_steps - self.position_steps
        if to_go == 0.0:
            self.speed_steps_s = 0.0
            return
        direction = 1.0 if to_go > 0 else -1.0
        if self.speed_steps_s * direction < 0:
            self.speed_steps_s += direction * self.accel_steps_s2 * dt_s
        else:
            self.speed_steps_s = direction * min(
                self.max_speed_steps_s,
                abs(self.speed_steps_s) + self.accel_steps_s2 * dt_s,
                math.sqrt(2.0 * self.accel_steps_s2 * abs(to_go)),
            )
        step = self.speed_steps_s * dt_s
        if step * direction >= abs(to_go):
            self.position_steps = self.target_steps
            self.speed_steps_s = 0.0
        else:
            self.position_steps += step

    def run_speed(self, dt_s: float) -> None:
        """Advance `dt_s` at the constant speed set (`runSpeed()`)."""
        self.position_steps += self.speed_steps_s * dt_s
        self.target_steps = self.position_steps
