"""From Joy messages to commands: pause, resume, gripper, reset, twists, switching arms."""

from __future__ import annotations

import pytest

from ar4sim.teleop.joystick import (
    JoystickTeleop,
    MoveGripper,
    Pause,
    Reset,
    SendTwist,
    SwitchArm,
)
from ar4sim.teleop.xbox import ZERO_TWIST, JoyLayoutError

REST = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0]
A, B, X, Y, LB, RB, BACK, START = range(8)


def buttons(*pressed: int) -> list[int]:
    out = [0] * 11
    for index in pressed:
        out[index] = 1
    return out


def kinds(commands) -> list[str]:
    return [type(c).__name__ for c in commands]


def test_a_twist_goes_to_the_live_arm_every_tick() -> None:
    teleop = JoystickTeleop(["left", "right"])
    up = [0.0, 0.5, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0]
    for _ in range(3):
        (command,) = teleop.tick(up, buttons())
        assert isinstance(command, SendTwist) and command.arm == "left"
        assert command.twist.linear == pytest.approx((0.0, 0.02, 0.0))


def test_b_pauses_a_resumes_and_a_paused_arm_gets_no_twists() -> None:
    teleop = JoystickTeleop([""])
    assert teleop.tick(REST, buttons(B)) == [Pause("", True)]
    assert teleop.tick(REST, buttons(B)) == []  # held: nothing more, no twist
    assert teleop.tick(REST, buttons()) == []
    assert teleop.tick(REST, buttons(A)) == [Pause("", False), SendTwist("", ZERO_TWIST)]
    assert kinds(teleop.tick(REST, buttons(A))) == ["SendTwist"]  # held A does not resume again


def test_gripper_buttons_act_once_per_press_and_y_wins() -> None:
    teleop = JoystickTeleop([""])
    assert teleop.tick(REST, buttons(Y))[0] == MoveGripper("", 0.014)
    assert kinds(teleop.tick(REST, buttons(Y))) == ["SendTwist"]  # held
    assert teleop.tick(REST, buttons(X))[0] == MoveGripper("", 0.0)
    assert teleop.tick(REST, buttons())[0] == SendTwist("", ZERO_TWIST)
    assert teleop.tick(REST, buttons(X, Y))[0] == MoveGripper("", 0.014)


def test_start_resets_and_nothing_reaches_that_arm_until_the_reset_is_done() -> None:
    teleop = JoystickTeleop(["left", "right"])
    teleop.tick(REST, buttons(B))  # a paused arm is resumed by its reset
    assert teleop.tick(REST, buttons(START)) == [Reset("left")]
    assert teleop.tick(REST, buttons()) == []
    assert teleop.tick(REST, buttons(START)) == []
    teleop.reset_done("left")
    assert kinds(teleop.tick(REST, buttons())) == ["SendTwist"]


def test_back_switches_arms_in_turn_and_the_other_arm_keeps_its_own_pause() -> None:
    teleop = JoystickTeleop(["left", "right"])
    teleop.tick(REST, buttons(B))  # pause left
    assert teleop.tick(REST, buttons(BACK)) == [SwitchArm("right", "left")]
    assert teleop.live_arm == "right"
    assert teleop.tick(REST, buttons(BACK)) == [SendTwist("right", ZERO_TWIST)]  # held: no switch
    assert teleop.tick(REST, buttons()) == [SendTwist("right", ZERO_TWIST)]
    teleop.tick(REST, buttons(START))  # right resets; left can still be switched to
    assert teleop.tick(REST, buttons(BACK)) == [SwitchArm("left", "right")]
    assert teleop.tick(REST, buttons()) == []  # left is still paused
    assert teleop.tick(REST, buttons(A)) == [Pause("left", False), SendTwist("left", ZERO_TWIST)]


def test_back_with_one_arm_does_nothing() -> None:
    teleop = JoystickTeleop([""])
    assert kinds(teleop.tick(REST, buttons(BACK))) == ["SendTwist"]


def test_bad_arms_and_bad_joy_messages() -> None:
    with pytest.raises(ValueError, match="at least one arm"):
        JoystickTeleop([])
    with pytest.raises(ValueError, match="name one arm twice"):
        JoystickTeleop(["left", "left"])
    teleop = JoystickTeleop([""])
    with pytest.raises(JoyLayoutError):
        teleop.tick([0.0, 0.0], buttons(B))
    # The refused message's buttons do not count as held: B on the next good one still pauses.
    assert teleop.tick(REST, buttons(B)) == [Pause("", True)]
