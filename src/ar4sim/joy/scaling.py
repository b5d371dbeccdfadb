"""SDL's int16 axis readings as joy publishes them: deadzone, range exactly [-1, 1], sign flipped.

SDL reports left and up as negative; ROS joysticks report them as positive, hence the flip.
"""

from __future__ import annotations

INT16_MAX = 32767
INT16_MIN = -32768

HAT_UP = 0x01
HAT_RIGHT = 0x02
HAT_DOWN = 0x04
HAT_LEFT = 0x08
"""SDL's hat bits (SDL_HAT_UP, …)."""


class AxisScale:
    """The map from a raw SDL axis value to the published one, for one deadzone."""

    def __init__(self, deadzone: float) -> None:
        self.deadzone = deadzone
        self._dead_raw = INT16_MAX * deadzone

    def __call__(self, raw: int) -> float:
        """Return the published value of raw SDL value `raw` (-32768..32767)."""
        # -32768 has no positive twin; reading it as -32767 makes the range symmetric.
        value = float(max(int(raw), -INT16_MAX))
        value = min(value, float(INT16_MAX))
        dead = self._dead_raw
        if -dead <= value <= dead:
            return 0.0
        # Shift past the deadzone and divide by what is left of the travel: full deflection is
        # exactly ±1 whatever the deadzone (upstream's smooth deadzone).
        shifted = value - dead if value > 0.0 else value + dead
        return -shifted / (INT16_MAX - dead)


def trigger_to_int16(raw: int) -> int:
    """Return a GameController trigger (0 released .. 32767 pressed) over the full int16 range.

    joy_node reads an Xbox trigger through the kernel as a full-range axis (released at the
    minimum), so after the usual flipped scaling it rests at +1.0 and reaches -1.0 pressed.
    """
    clamped = min(max(int(raw), 0), INT16_MAX)
    return 2 * clamped - INT16_MAX


def hat_axes(value: int) -> tuple[float, float]:
    """Return the (x, y) axis pair of an SDL hat: left +1 / right -1, up +1 / down -1."""
    x = (1.0 if value & HAT_LEFT else 0.0) - (1.0 if value & HAT_RIGHT else 0.0)
    y = (1.0 if value & HAT_UP else 0.0) - (1.0 if value & HAT_DOWN else 0.0)
    return x, y
