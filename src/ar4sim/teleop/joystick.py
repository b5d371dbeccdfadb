"""From a stream of Joy messages to commands for one of several arms.

The rules are those of the AR4 examples' `joystick_servo.py`, read every `period` (0.05 s) from
the latest Joy message: B pauses servo and A resumes it; while it runs, Y opens the gripper, X
closes it, and the sticks, triggers and bumpers make a twist published every tick; Start
pauses servo, moves the arm to the reset pose, opens the gripper and resumes. Two differences,
both so that a held button does one thing: buttons act when pressed (upstream acts on every
tick a button is held, sending a gripper goal 20 times a second), and Back (6), unused
upstream, makes the next arm the live one. Nothing happens to an arm while it resets.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from ar4sim.teleop.xbox import (
    ANGULAR_SCALE,
    BUTTON_A,
    BUTTON_B,
    BUTTON_BACK,
    BUTTON_START,
    BUTTON_X,
    BUTTON_Y,
    LINEAR_SCALE,
    ZERO_TWIST,
    Twist,
    twist_from_joy,
)

GRIPPER_OPEN_M = 0.014
GRIPPER_CLOSED_M = 0.0


@dataclass(frozen=True)
class SendTwist:
    """Publish `twist` to the live arm's servo."""

    arm: str
    twist: Twist


@dataclass(frozen=True)
class Pause:
    """Pause (`paused` True) or resume the arm's servo."""

    arm: str
    paused: bool


@dataclass(frozen=True)
class MoveGripper:
    """Send the arm's gripper to `position` (m)."""

    arm: str
    position: float


@dataclass(frozen=True)
class Reset:
    """Pause servo, move the arm to the reset pose, open the gripper, resume."""

    arm: str


@dataclass(frozen=True)
class SwitchArm:
    """`arm` is live now; `previous` gets a zero twist so that it stops at once."""

    arm: str
    previous: str


Command = SendTwist | Pause | MoveGripper | Reset | SwitchArm


@dataclass
class JoystickTeleop:
    """Which arm is live, which servos are paused or resetting, the buttons of the last tick."""

    arms: Sequence[str]
    linear_scale: float = LINEAR_SCALE
    angular_scale: float = ANGULAR_SCALE
    live: int = 0
    paused: set[str] = field(default_factory=set)
    resetting: set[str] = field(default_factory=set)
    _held: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        if not self.arms:
            raise ValueError("teleoperation needs at least one arm")
        if len(set(self.arms)) != len(self.arms):
            raise ValueError(f"arms {list(self.arms)!r} name one arm twice")

    @property
    def live_arm(self) -> str:
        """Return the arm the pad drives."""
        return self.arms[self.live]

    def _pressed(self, buttons: Sequence[int], index: int) -> bool:
        was = self._held[index] if index < len(self._held) else 0
        return bool(buttons[index]) and not was

    def tick(self, axes: Sequence[float], buttons: Sequence[int]) -> list[Command]:
        """Return what the latest Joy message asks for (raises JoyLayoutError on a bad one)."""
        twist = twist_from_joy(axes, buttons, self.linear_scale, self.angular_scale)
        try:
            return self._commands(twist, buttons)
        finally:
            self._held = tuple(int(b) for b in buttons)

    def _commands(self, twist: Twist, buttons: Sequence[int]) -> list[Command]:
        arm = self.live_arm
        if self._pressed(buttons, BUTTON_BACK) and len(self.arms) > 1:
            self.live = (self.live + 1) % len(self.arms)
            return [SwitchArm(self.live_arm, arm)]
        if arm in self.resetting:
            return []
        if self._pressed(buttons, BUTTON_START):
            self.resetting.add(arm)
            self.paused.discard(arm)  # the reset resumes servo at its end
            return [Reset(arm)]
        out: list[Command] = []
        if arm not in self.paused and self._pressed(buttons, BUTTON_B):
            self.paused.add(arm)
            out.append(Pause(arm, True))
        elif arm in self.paused and self._pressed(buttons, BUTTON_A):
            self.paused.discard(arm)
            out.append(Pause(arm, False))
        if arm in self.paused:
            return out
        if self._pressed(buttons, BUTTON_Y):
            out.append(MoveGripper(arm, GRIPPER_OPEN_M))
        elif self._pressed(buttons, BUTTON_X):
            out.append(MoveGripper(arm, GRIPPER_CLOSED_M))
        out.append(SendTwist(arm, twist))
        return out

    def reset_done(self, arm: str) -> None:
        """Note that `arm` finished (or gave up) its reset; its servo runs again."""
        self.resetting.discard(arm)


__all__ = [
    "ZERO_TWIST",
    "Command",
    "JoystickTeleop",
    "MoveGripper",
    "Pause",
    "Reset",
    "SendTwist",
    "SwitchArm",
]
