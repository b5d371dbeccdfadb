"""What an emulated AR4 is: its model, firmware versions, clocks and power-up pose, validated."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from ar4sim.emulator.models import CALIBRATION_SPEED_CHOICES, MODELS, NUM_JOINTS

TEENSY_FIRMWARE_VERSION = "2.1.0"
"""The version the published sketch reports (and the driver expects)."""
NANO_FIRMWARE_VERSION = "0.1.0"
"""The version the published Nano sketch reports."""


class EmulatorError(Exception):
    """The emulator cannot start or was asked something it cannot do (the message says why)."""


@dataclass(frozen=True)
class EmulatorOptions:
    """How to build the emulated arm; every field is checked when the emulator is made.

    `time_scale` runs the firmware's clock that many times faster than the wall clock (motion,
    velocity estimates and time limits alike); `calibration_time_scale` does the same while a JC
    runs, so homing takes seconds of wall time while every firmware time limit still holds in
    firmware time. `power_up_deg` is where the joints physically stand at power-up, in the
    firmware frame (°); None means the model's rest pose, where a homed arm is parked.
    """

    model: str = "mk3"
    gripper: bool = False
    firmware_version: str = TEENSY_FIRMWARE_VERSION
    nano_firmware_version: str = NANO_FIRMWARE_VERSION
    time_scale: float = 1.0
    calibration_time_scale: float = 1.0
    calibration_speed: str = "doubled"
    power_up_deg: Sequence[float] | None = None
    gripper_current_a: float = 0.0

    def validate(self) -> None:
        """Raise EmulatorError naming the first field that is wrong and what is valid."""
        if self.model not in MODELS:
            raise EmulatorError(
                f"unknown AR4 model {self.model!r}: valid models are {', '.join(MODELS)}"
            )
        if self.calibration_speed not in CALIBRATION_SPEED_CHOICES:
            raise EmulatorError(
                f"unknown calibration_speed {self.calibration_speed!r}: valid are "
                f"{', '.join(CALIBRATION_SPEED_CHOICES)}"
            )
        for name in ("firmware_version", "nano_firmware_version"):
            text = getattr(self, name)
            if not text or any(c in text for c in "\r\n") or not text.isprintable():
                raise EmulatorError(
                    f"{name} {text!r} is not a version: give printable text such as '2.1.0'"
                )
        for name in ("time_scale", "calibration_time_scale"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise EmulatorError(f"{name} must be a finite number > 0, not {value!r}")
        if not math.isfinite(self.gripper_current_a):
            raise EmulatorError(f"gripper_current_a must be finite, not {self.gripper_current_a}")
        if self.power_up_deg is not None:
            pose = list(self.power_up_deg)
            if len(pose) != NUM_JOINTS or not all(math.isfinite(float(v)) for v in pose):
                raise EmulatorError(
                    f"power_up_deg must be {NUM_JOINTS} finite angles (firmware frame, degrees),"
                    f" not {pose!r}"
                )
