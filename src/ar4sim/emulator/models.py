"""The Teensy firmware's per-model constants (spec ar4-driver §2.2), in the units the sketch uses.

Single precision matters: the sketch keeps steps/deg as `float`, so every conversion that the
replies show (joint degrees, the full-range encoder counts) is computed with float32 here too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MODELS: tuple[str, ...] = ("mk1", "mk2", "mk3")
JOINT_LETTERS = "ABCDEF"
NUM_JOINTS = 6

MAX_SPEED_DEG_S = 60.0
"""Speed limit of every joint (°/s): MV clips to it, MT plans with it."""
MAX_ACCEL_DEG_S2 = 30.0
"""Acceleration of every joint (°/s²) in AccelStepper's trapezoid."""

CAL_SPEED_STEPS_S = (500.0, 500.0, 500.0, 500.0, 250.0, 500.0)
"""Calibration speed per joint (motor steps/s), the same on every model at the spec's commit."""

ENC_DIR = (-1, 1, 1, 1, 1, 1)
"""+1 where the encoder counts the way the motor steps, -1 where it counts against (joint_1)."""
CAL_DIR = (-1, -1, 1, -1, -1, 1)
"""Direction (in firmware degrees) each joint runs to reach its limit switch."""
ENC_MAX_AT_ANGLE_MIN = (1, 0, 1, 0, 0, 1)
"""1 where calibration writes the full-range count at the switch, 0 where it writes 0."""

CALIBRATION_SPEED_CHOICES: tuple[str, ...] = ("doubled", "published")
"""How fast mk3 homes. `published`: 500 steps/s as in the sketch, whose doubled mk3 steps/deg make
joint_1 and joint_4 need 30-36 s to reach their switch, over the 20 s limit, so calibration from
rest fails as the spec derives. `doubled`: twice that on mk3, as if the sketch had doubled its
calibration speed with its steps; every model then homes within the firmware's time limits."""


@dataclass(frozen=True)
class ModelConstants:
    """Every number the firmware uses for one AR4 model, per joint A…F."""

    name: str
    steps_per_deg: tuple[float, ...]
    enc_mult: tuple[float, ...]
    limit_min_deg: tuple[int, ...]
    limit_max_deg: tuple[int, ...]
    rest_motor_steps: tuple[int, ...]
    cal_speed_steps_s: tuple[float, ...]

    def full_range_counts(self, joint: int) -> int:
        """Return the encoder count of the joint's whole range, truncated as the sketch does."""
        span = np.float32(self.limit_max_deg[joint] - self.limit_min_deg[joint])
        value = np.float32(self.steps_per_deg[joint]) * span * np.float32(self.enc_mult[joint])
        return int(value)

    def switch_counts(self, joint: int) -> int:
        """Return the encoder count calibration writes when the joint sits on its switch."""
        return self.full_range_counts(joint) * ENC_MAX_AT_ANGLE_MIN[joint]

    def firmware_range_deg(self, joint: int) -> tuple[float, float]:
        """Return the joint's firmware-frame range (°): [0, span], joint_1 [-span, 0].

        The encoder value written at the switch fixes where the frame's zero lies: joint_1 counts
        down from its URDF maximum, the others up from their URDF minimum (spec §1.6).
        """
        span = float(self.limit_max_deg[joint] - self.limit_min_deg[joint])
        return (-span, 0.0) if ENC_DIR[joint] < 0 else (0.0, span)

    def switch_deg(self, joint: int) -> float:
        """Return where (firmware °) the joint's limit switch closes: the end CAL_DIR runs to."""
        low, high = self.firmware_range_deg(joint)
        return low if CAL_DIR[joint] < 0 else high

    def rest_deg(self, joint: int) -> float:
        """Return the rest pose of the joint in firmware degrees, as JP reports it after homing."""
        return motor_steps_to_deg(self.rest_motor_steps[joint], self.steps_per_deg[joint], joint)


def motor_steps_to_deg(motor_steps: int, steps_per_deg: float, joint: int) -> float:
    """Return firmware degrees from encoder-derived motor steps, in the sketch's float32 maths."""
    value = np.float32(motor_steps) / np.float32(steps_per_deg) * np.float32(ENC_DIR[joint])
    return float(value)


_MK12_STEPS = (44.44444444, 55.55555556, 55.55555556, 42.72664356, 21.86024888, 22.22222222)


def model_constants(name: str, calibration_speed: str = "doubled") -> ModelConstants:
    """Return the constants of model `name` (mk1, mk2, mk3); fail naming the valid ones."""
    if name not in MODELS:
        raise ValueError(f"unknown AR4 model {name!r}: valid models are {', '.join(MODELS)}")
    if calibration_speed not in CALIBRATION_SPEED_CHOICES:
        raise ValueError(
            f"unknown calibration speed {calibration_speed!r}: valid are "
            f"{', '.join(CALIBRATION_SPEED_CHOICES)}"
        )
    if name == "mk3":
        cal: tuple[float, ...] = CAL_SPEED_STEPS_S
        if calibration_speed == "doubled":
            cal = tuple(2.0 * speed for speed in CAL_SPEED_STEPS_S)
        return ModelConstants(
            name="mk3",
            steps_per_deg=(
                88.88888888, 111.11111112, 111.11111112, 99.55555554, 43.72049776, 44.44444444
            ),
            enc_mult=(5.0, 5.0, 5.0, 5.0, 2.5, 5.0),
            limit_min_deg=(-170, -42, -89, -180, -105, -180),
            limit_max_deg=(170, 90, 52, 180, 105, 180),
            rest_motor_steps=(15110, 4666, 9888, 17920, 4590, 8000),
            cal_speed_steps_s=cal,
        )
    steps = _MK12_STEPS if name == "mk1" else _MK12_STEPS[:3] + (49.77777777,) + _MK12_STEPS[4:]
    return ModelConstants(
        name=name,
        steps_per_deg=steps,
        enc_mult=(10.0, 10.0, 10.0, 10.0, 5.0, 10.0),
        limit_min_deg=(-170, -42, -89, -165, -105, -155),
        limit_max_deg=(170, 90, 52, 165, 105, 155),
        rest_motor_steps=(7555, 2333, 4944, 7049, 2295, 3431),
        cal_speed_steps_s=CAL_SPEED_STEPS_S,
    )
