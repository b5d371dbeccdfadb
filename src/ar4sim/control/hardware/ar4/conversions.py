"""Units, wire formats and reply parsing of the AR4 boards (no I/O here, so all of it is testable).

The Teensy speaks degrees and deg/s in its own joint frame; ROS speaks radians in the URDF frame.
The two frames differ by one offset per joint (`position_offset`, degrees, from
`config/joint_offsets/mkN.yaml`): `urdf_deg = firmware_deg + offset`. Velocities carry no offset.
The Nano gripper speaks servo degrees; ROS speaks jaw travel in metres.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

JOINT_LETTERS = "ABCDEF"
"""Letters the Teensy uses for joint_1 … joint_6, in `<ros2_control>` joint order."""

FIRMWARE_LIMIT = 380.0
"""A position above this makes the firmware print a panic line and ignore the whole MT."""


class ReplyError(ValueError):
    """A line from a board that does not have the shape the protocol gives it."""


def deg_to_rad(value: float) -> float:
    """Return `value` degrees in radians."""
    return value * math.pi / 180.0


def rad_to_deg(value: float) -> float:
    """Return `value` radians in degrees."""
    return value * 180.0 / math.pi


def firmware_to_urdf_rad(firmware_deg: Sequence[float], offsets_deg: Sequence[float]) -> list[
    float
]:
    """Return joint positions in URDF radians from JP degrees (offset added, then converted)."""
    return [deg_to_rad(d + o) for d, o in zip(firmware_deg, offsets_deg, strict=True)]


def urdf_rad_to_firmware(positions_rad: Sequence[float], offsets_deg: Sequence[float]) -> list[
    float
]:
    """Return MT degrees in the firmware frame from URDF radians (converted, then offset taken)."""
    return [rad_to_deg(r) - o for r, o in zip(positions_rad, offsets_deg, strict=True)]


def format_value(value: float) -> str:
    """Return `value` as C's `%f` prints it: fixed point, six decimals, never an exponent.

    The firmware's `toFloat` stops at an `e`, and NaN or infinity have no defined meaning to it,
    so anything not finite is refused here rather than sent.
    """
    if not math.isfinite(value):
        raise ValueError(f"cannot send {value!r} to the Teensy: only finite numbers are valid")
    text = f"{value:.6f}"
    # "-0.000000" is what %f prints too, but a clean zero reads better in logs and tests
    return "0.000000" if text == "-0.000000" else text


def joint_command(header: str, values: Sequence[float]) -> str:
    """Return an `MV`/`MT` line: header, all six letters each with a `%f` value, then newline."""
    if header not in ("MV", "MT"):
        raise ValueError(f"'{header}' is not a motion command; valid: MV, MT")
    if len(values) != len(JOINT_LETTERS):
        raise ValueError(f"{header} needs {len(JOINT_LETTERS)} values (A-F), got {len(values)}")
    body = "".join(f"{letter}{format_value(v)}" for letter, v in zip(JOINT_LETTERS, values,
                                                                      strict=True))
    return f"{header}{body}\n"


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)"
_JOINT_REPLY = re.compile("".join(f"{letter}({_NUMBER})" for letter in JOINT_LETTERS) + "$")
_INT = r"[-+]?\d+"
_CAL_REPLY = re.compile("".join(f"{letter}({_INT})" for letter in JOINT_LETTERS) + "$")
_ST_REPLY = re.compile(r"A([01])B([^C]*)C([01])D(.*)$")


def parse_joint_values(line: str, header: str) -> list[float]:
    """Return the six numbers of a `JP`/`JV` reply, or raise ReplyError naming what is wrong.

    Upstream keeps whatever letters it finds and silently returns a short vector; a reply that
    does not carry exactly A-F with one finite number each is refused here instead.
    """
    if not line.startswith(header):
        raise ReplyError(f"expected a '{header}' reply, got {line!r}")
    match = _JOINT_REPLY.match(line, len(header))
    if match is None:
        raise ReplyError(f"unparseable '{header}' reply {line!r}: expected {header}A<number>"
                         "B<number>…F<number>")
    values = [float(g) for g in match.groups()]
    if not all(math.isfinite(v) for v in values):
        raise ReplyError(f"'{header}' reply {line!r} holds a value that is not finite")
    return values


def parse_calibration(line: str) -> list[int]:
    """Return the six raw encoder counts of a `JC` reply, or raise ReplyError."""
    match = _CAL_REPLY.match(line, 2) if line.startswith("JC") else None
    if match is None:
        raise ReplyError(f"unparseable calibration reply {line!r}: expected JCA<int>B<int>…F<int>")
    return [int(g) for g in match.groups()]


def parse_estop(line: str) -> bool:
    """Return True when an `ES` reply says the e-stop is latched (`ES1`), False for `ES0`."""
    if line == "ES1":
        return True
    if line == "ES0":
        return False
    raise ReplyError(f"unparseable e-stop reply {line!r}: expected ES0 or ES1")


def parse_handshake(line: str) -> tuple[bool, str, bool, str]:
    """Return (version matches, firmware version, model matches, model set) of an `ST` reply."""
    match = _ST_REPLY.match(line, 2) if line.startswith("ST") else None
    if match is None:
        raise ReplyError(f"unparseable handshake reply {line!r}: expected "
                         "STA<0|1>B<version>C<0|1>D<model>")
    version_ok, version, model_ok, model = match.groups()
    return version_ok == "1", version, model_ok == "1", model


class GripperMapping:
    """Jaw travel (m) ↔ servo angle (degrees), linear between the closed and open ends."""

    def __init__(self, closed_m: float, open_m: float, closed_angle: int, open_angle: int) -> None:
        if not closed_angle < open_angle:
            raise ValueError(f"closed_servo_angle ({closed_angle}) must be below "
                             f"open_servo_angle ({open_angle})")
        if not closed_m < open_m:
            raise ValueError(f"the jaw's closed position ({closed_m} m) must be below its open "
                             f"position ({open_m} m); check gripper_jaw1_joint's URDF limits")
        self.closed_m = closed_m
        self.open_m = open_m
        self.closed_angle = closed_angle
        self.open_angle = open_angle

    def clamp(self, position_m: float) -> float:
        """Return `position_m` inside [closed, open] (upstream maps without clamping)."""
        return min(max(position_m, self.closed_m), self.open_m)

    def to_angle(self, position_m: float) -> int:
        """Return the servo angle for a jaw position, clamped to the jaw's travel first.

        Truncation toward zero as upstream's `int(...)`, so a given command sends the same angle.
        """
        pos = self.clamp(position_m)
        span = self.open_angle - self.closed_angle
        fraction = (pos - self.closed_m) / (self.open_m - self.closed_m)
        # a hair of slack so 0.014 m maps to 35, not 34.999999 → 34
        return int(self.closed_angle + fraction * span + 1e-9)

    def to_position(self, angle: float) -> float:
        """Return the jaw position for a servo angle."""
        span = self.open_angle - self.closed_angle
        return (angle - self.closed_angle) / span * (self.open_m - self.closed_m) + self.closed_m
