"""The orders joy publishes: joy_node's Xbox order from a GameController, SDL's own, raw."""

from __future__ import annotations

import pytest

from ar4sim.joy import layout as L
from ar4sim.joy.layout import (
    AxisChange,
    ButtonChange,
    GameControllerLayout,
    JoystickLayout,
    XboxLayout,
)
from ar4sim.joy.scaling import HAT_LEFT, HAT_UP, AxisScale
from ar4sim.joy.sdl import load_sdl


def test_enum_numbers_are_sdls() -> None:
    sdl = load_sdl()
    for name in ("A", "B", "X", "Y", "BACK", "GUIDE", "START", "LEFTSTICK", "RIGHTSTICK",
                 "LEFTSHOULDER", "RIGHTSHOULDER", "DPAD_UP", "DPAD_DOWN", "DPAD_LEFT",
                 "DPAD_RIGHT"):
        assert getattr(L, f"BUTTON_{name}") == getattr(sdl, f"SDL_CONTROLLER_BUTTON_{name}")
    assert L.CONTROLLER_BUTTONS == sdl.SDL_CONTROLLER_BUTTON_MAX
    for name in ("LEFTX", "LEFTY", "RIGHTX", "RIGHTY", "TRIGGERLEFT", "TRIGGERRIGHT"):
        assert getattr(L, f"AXIS_{name}") == getattr(sdl, f"SDL_CONTROLLER_AXIS_{name}")
    assert L.CONTROLLER_AXES == sdl.SDL_CONTROLLER_AXIS_MAX


def test_xbox_order_buttons() -> None:
    xbox = XboxLayout(AxisScale(0.05))
    expected = {L.BUTTON_A: 0, L.BUTTON_B: 1, L.BUTTON_X: 2, L.BUTTON_Y: 3,
                L.BUTTON_LEFTSHOULDER: 4, L.BUTTON_RIGHTSHOULDER: 5, L.BUTTON_BACK: 6,
                L.BUTTON_START: 7, L.BUTTON_GUIDE: 8, L.BUTTON_LEFTSTICK: 9,
                L.BUTTON_RIGHTSTICK: 10}
    for source, slot in expected.items():
        assert xbox.button(source, True) == [ButtonChange(slot, True)]
        assert xbox.button(source, False) == [ButtonChange(slot, False)]
    assert (xbox.n_axes, xbox.n_buttons) == (8, 11)
    for extra in range(15, 21):  # MISC1, paddles, touchpad have no slot
        assert xbox.button(extra, True) == []


def test_xbox_order_axes_signs_and_triggers() -> None:
    xbox = XboxLayout(AxisScale(0.05))
    assert xbox.axis(L.AXIS_LEFTX, -32768) == [AxisChange(0, 1.0)]  # left +
    assert xbox.axis(L.AXIS_LEFTY, -32768) == [AxisChange(1, 1.0)]  # up +
    assert xbox.axis(L.AXIS_RIGHTX, 32767) == [AxisChange(3, -1.0)]
    assert xbox.axis(L.AXIS_RIGHTY, 32767) == [AxisChange(4, -1.0)]
    assert xbox.axis(L.AXIS_TRIGGERLEFT, 0) == [AxisChange(2, 1.0)]  # released
    assert xbox.axis(L.AXIS_TRIGGERLEFT, 32767) == [AxisChange(2, -1.0)]  # pressed
    assert xbox.axis(L.AXIS_TRIGGERRIGHT, 32767) == [AxisChange(5, -1.0)]
    assert xbox.axis(L.AXIS_TRIGGERRIGHT, 16384) == [AxisChange(5, 0.0)]  # half: deadzone
    assert xbox.axis(7, 100) == []


def test_xbox_order_dpad_is_a_hat_pair() -> None:
    xbox = XboxLayout(AxisScale(0.05))
    assert xbox.button(L.BUTTON_DPAD_LEFT, True) == [AxisChange(6, 1.0, immediate=True)]
    assert xbox.button(L.BUTTON_DPAD_RIGHT, True) == [AxisChange(6, 0.0, immediate=True)]
    assert xbox.button(L.BUTTON_DPAD_LEFT, False) == [AxisChange(6, -1.0, immediate=True)]
    assert xbox.button(L.BUTTON_DPAD_UP, True) == [AxisChange(7, 1.0, immediate=True)]
    assert xbox.button(L.BUTTON_DPAD_UP, False) == [AxisChange(7, 0.0, immediate=True)]
    assert xbox.button(L.BUTTON_DPAD_DOWN, True) == [AxisChange(7, -1.0, immediate=True)]


def test_xbox_initial_axes_from_the_controller_state() -> None:
    xbox = XboxLayout(AxisScale(0.0))
    raw = {L.AXIS_LEFTX: 32767, L.AXIS_TRIGGERLEFT: 0, L.AXIS_TRIGGERRIGHT: 32767}
    pressed = {L.BUTTON_DPAD_UP}
    axes = xbox.initial_axes(lambda a: raw.get(a, 0), lambda b: int(b in pressed),
                             lambda h: 0)
    assert axes == [-1.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 1.0]
    # The D-pad state read at open is the one the next press combines with.
    assert xbox.button(L.BUTTON_DPAD_DOWN, True) == [AxisChange(7, 0.0, immediate=True)]


def test_game_controller_order_is_sdls_with_triggers_zero_to_minus_one() -> None:
    gc = GameControllerLayout(AxisScale(0.05))
    assert (gc.n_axes, gc.n_buttons) == (6, 21)
    assert gc.button(L.BUTTON_BACK, True) == [ButtonChange(4, True)]
    assert gc.button(L.BUTTON_START, True) == [ButtonChange(6, True)]
    assert gc.button(20, True) == [ButtonChange(20, True)]
    assert gc.axis(L.AXIS_TRIGGERLEFT, 0) == [AxisChange(4, 0.0)]
    assert gc.axis(L.AXIS_TRIGGERRIGHT, 32767) == [AxisChange(5, -1.0)]
    assert gc.axis(L.AXIS_LEFTX, -32768) == [AxisChange(0, 1.0)]
    assert gc.initial_axes(lambda a: 0, lambda b: 0, lambda h: 0) == [0.0] * 6


@pytest.mark.parametrize("hats", [1, 2])
def test_raw_joystick_order_axes_then_hat_pairs_then_buttons(hats: int) -> None:
    raw = JoystickLayout(AxisScale(0.05), n_axes=3, n_hats=hats, n_buttons=4)
    assert (raw.n_axes, raw.n_buttons) == (3 + 2 * hats, 4)
    assert raw.axis(2, 32767) == [AxisChange(2, -1.0)]
    assert raw.axis(3, 32767) == []  # the hats' slots are not raw axes
    last = hats - 1
    assert raw.hat(last, HAT_LEFT | HAT_UP) == [AxisChange(3 + 2 * last, 1.0, immediate=True),
                                                AxisChange(4 + 2 * last, 1.0, immediate=True)]
    assert raw.button(3, True) == [ButtonChange(3, True)]
    assert raw.button(4, True) == []
    assert raw.initial_axes(lambda a: -32768, lambda b: 0,
                            lambda h: HAT_LEFT) == [1.0] * 3 + [1.0, 0.0] * hats
