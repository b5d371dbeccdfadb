"""The AR4 examples' Xbox mapping: joy_node's axes and buttons to a twist in `base_link`.

Facts of the upstream `joystick_servo.py`: the left stick moves in x/y, the triggers in z, the
right stick turns about x/y, the bumpers about z; linear speeds scale by 0.04 m/s and angular by
0.3 rad/s per unit of stick.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

# joy_node's order for an Xbox pad on Linux (spec §7).
AXIS_LEFT_X, AXIS_LEFT_Y, AXIS_LT, AXIS_RIGHT_X, AXIS_RIGHT_Y, AXIS_RT = range(6)
BUTTON_A, BUTTON_B, BUTTON_X, BUTTON_Y, BUTTON_LB, BUTTON_RB, BUTTON_BACK, BUTTON_START = range(8)
#: What the mapping reads: a pad reporting fewer cannot drive the arm.
AXES_NEEDED = AXIS_RT + 1
BUTTONS_NEEDED = BUTTON_START + 1

LINEAR_SCALE = 0.04  # m/s per unit of stick
ANGULAR_SCALE = 0.3  # rad/s per unit of stick


class JoyLayoutError(ValueError):
    """A Joy message has fewer axes or buttons than the mapping reads."""


@dataclass(frozen=True)
class Twist:
    """A Cartesian velocity: linear (m/s) and angular (rad/s), x y z each."""

    linear: tuple[float, float, float]
    angular: tuple[float, float, float]

    @property
    def is_zero(self) -> bool:
        """Tell whether every component is zero."""
        return not any(self.linear) and not any(self.angular)


ZERO_TWIST = Twist((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


def check_layout(axes: Sequence[float], buttons: Sequence[int]) -> None:
    """Raise JoyLayoutError unless the message has the axes and buttons the mapping reads."""
    if len(axes) < AXES_NEEDED or len(buttons) < BUTTONS_NEEDED:
        raise JoyLayoutError(
            f"the Xbox mapping reads {AXES_NEEDED} axes and {BUTTONS_NEEDED} buttons; this pad "
            f"reports {len(axes)} axes and {len(buttons)} buttons (joy_node's Xbox order: axes "
            "LX LY LT RX RY RT, buttons A B X Y LB RB Back Start)"
        )
    for index in range(AXES_NEEDED):
        if not math.isfinite(axes[index]) or abs(axes[index]) > 1.0:
            raise JoyLayoutError(f"axis {index} is {axes[index]!r}; axes are in [-1, 1]")


def twist_from_joy(
    axes: Sequence[float],
    buttons: Sequence[int],
    linear_scale: float = LINEAR_SCALE,
    angular_scale: float = ANGULAR_SCALE,
) -> Twist:
    """Return the twist the sticks, triggers and bumpers ask for (raises JoyLayoutError)."""
    check_layout(axes, buttons)
    s = linear_scale
    x = -s * axes[AXIS_LEFT_X]
    y = s * axes[AXIS_LEFT_Y]
    # Triggers rest at +1 and reach -1 fully pressed; LT lowers, RT raises, LT wins.
    z = 0.0
    if axes[AXIS_LT] < 1.0:
        z = 0.5 * s * (axes[AXIS_LT] - 1.0)
    elif axes[AXIS_RT] < 1.0:
        z = -0.5 * s * (axes[AXIS_RT] - 1.0)
    r = angular_scale
    roll = -r * axes[AXIS_RIGHT_Y]
    pitch = -r * axes[AXIS_RIGHT_X]
    yaw = 0.0
    if buttons[BUTTON_LB] > 0:
        yaw = r
    elif buttons[BUTTON_RB] > 0:
        yaw = -r
    # Adding 0.0 turns the -0.0 of a negated resting stick into 0.0.
    return Twist((x + 0.0, y + 0.0, z + 0.0), (roll + 0.0, pitch + 0.0, yaw))
