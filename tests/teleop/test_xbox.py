"""The Xbox mapping of the AR4 examples: joy_node's axes and buttons to a twist."""

from __future__ import annotations

import math

import pytest

from ar4sim.teleop.xbox import JoyLayoutError, twist_from_joy

REST_AXES = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0]  # triggers rest at +1
NO_BUTTONS = [0] * 11


def axes(**set_: float) -> list[float]:
    names = ["lx", "ly", "lt", "rx", "ry", "rt"]
    out = list(REST_AXES)
    for name, value in set_.items():
        out[names.index(name)] = value
    return out


def test_resting_pad_is_a_zero_twist_without_negative_zeros() -> None:
    twist = twist_from_joy(REST_AXES, NO_BUTTONS)
    assert twist.is_zero
    assert all(math.copysign(1.0, v) == 1.0 for v in twist.linear + twist.angular)


@pytest.mark.parametrize(("stick", "expected"), [
    ({"lx": 1.0}, ((-0.04, 0.0, 0.0), (0.0, 0.0, 0.0))),   # stick left → -x
    ({"ly": 0.5}, ((0.0, 0.02, 0.0), (0.0, 0.0, 0.0))),    # stick up → +y
    ({"lt": -1.0}, ((0.0, 0.0, -0.04), (0.0, 0.0, 0.0))),  # LT fully → down
    ({"rt": 0.0}, ((0.0, 0.0, 0.02), (0.0, 0.0, 0.0))),    # RT half → up at half speed
    ({"lt": 0.0, "rt": -1.0}, ((0.0, 0.0, -0.02), (0.0, 0.0, 0.0))),  # LT wins over RT
    ({"ry": 1.0}, ((0.0, 0.0, 0.0), (-0.3, 0.0, 0.0))),
    ({"rx": -0.5}, ((0.0, 0.0, 0.0), (0.0, 0.15, 0.0))),
])
def test_sticks_and_triggers(stick: dict[str, float], expected) -> None:
    twist = twist_from_joy(axes(**stick), NO_BUTTONS)
    assert twist.linear == pytest.approx(expected[0])
    assert twist.angular == pytest.approx(expected[1])


def test_bumpers_turn_about_z_and_lb_wins() -> None:
    lb = [0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0]
    rb = [0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0]
    both = [0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0]
    assert twist_from_joy(REST_AXES, lb).angular == (0.0, 0.0, 0.3)
    assert twist_from_joy(REST_AXES, rb).angular == (0.0, 0.0, -0.3)
    assert twist_from_joy(REST_AXES, both).angular == (0.0, 0.0, 0.3)


def test_scales_are_parameters() -> None:
    twist = twist_from_joy(axes(ly=1.0, ry=1.0), NO_BUTTONS, linear_scale=0.1, angular_scale=1.0)
    assert twist.linear == pytest.approx((0.0, 0.1, 0.0))
    assert twist.angular == pytest.approx((-1.0, 0.0, 0.0))


def test_a_pad_with_too_few_axes_or_buttons_or_bad_values_is_refused() -> None:
    with pytest.raises(JoyLayoutError, match="reads 6 axes and 8 buttons; this pad reports 4 axes"):
        twist_from_joy([0.0] * 4, NO_BUTTONS)
    with pytest.raises(JoyLayoutError, match="reports 8 axes and 5 buttons"):
        twist_from_joy(REST_AXES, [0] * 5)
    with pytest.raises(JoyLayoutError, match=r"axis 1 is nan; axes are in \[-1, 1\]"):
        twist_from_joy(axes(ly=float("nan")), NO_BUTTONS)
    with pytest.raises(JoyLayoutError, match="axis 0 is 3.0"):
        twist_from_joy(axes(lx=3.0), NO_BUTTONS)
