"""Which slot of the Joy message each control of a pad lands in, for the three orders published.

- `XboxLayout`: joy_node's order for an Xbox pad on Linux, built from SDL's GameController API so
  that every pad SDL has a mapping for comes out the same (see docs/joy.md for why).
- `GameControllerLayout`: game_controller_node's order: SDL's GameController enums as they are.
- `JoystickLayout`: a device without a GameController mapping, in SDL's raw Joystick order
  (axes, then two axes per hat, buttons), as joy_node reads every device upstream.

A layout turns one SDL event into the changes it makes (`AxisChange`, `ButtonChange`); it keeps
no state but what it needs to combine events (the four D-pad buttons into two axes).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass

from ar4sim.joy.scaling import AxisScale, hat_axes, trigger_to_int16

# SDL_GameControllerButton and SDL_GameControllerAxis (SDL 2.0.14+), as SDL numbers them.
BUTTON_A, BUTTON_B, BUTTON_X, BUTTON_Y = 0, 1, 2, 3
BUTTON_BACK, BUTTON_GUIDE, BUTTON_START = 4, 5, 6
BUTTON_LEFTSTICK, BUTTON_RIGHTSTICK = 7, 8
BUTTON_LEFTSHOULDER, BUTTON_RIGHTSHOULDER = 9, 10
BUTTON_DPAD_UP, BUTTON_DPAD_DOWN, BUTTON_DPAD_LEFT, BUTTON_DPAD_RIGHT = 11, 12, 13, 14
CONTROLLER_BUTTONS = 21
"""SDL_CONTROLLER_BUTTON_MAX: A … TOUCHPAD (MISC1, PADDLE1–4 and TOUCHPAD after the D-pad)."""
AXIS_LEFTX, AXIS_LEFTY, AXIS_RIGHTX, AXIS_RIGHTY = 0, 1, 2, 3
AXIS_TRIGGERLEFT, AXIS_TRIGGERRIGHT = 4, 5
CONTROLLER_AXES = 6

XBOX_BUTTONS = (BUTTON_A, BUTTON_B, BUTTON_X, BUTTON_Y, BUTTON_LEFTSHOULDER,
                BUTTON_RIGHTSHOULDER, BUTTON_BACK, BUTTON_START, BUTTON_GUIDE,
                BUTTON_LEFTSTICK, BUTTON_RIGHTSTICK)
"""joy_node's buttons 0–10 with an Xbox pad on Linux: A B X Y LB RB Back Start Guide LS RS."""
XBOX_STICK_AXES = {AXIS_LEFTX: 0, AXIS_LEFTY: 1, AXIS_RIGHTX: 3, AXIS_RIGHTY: 4}
XBOX_TRIGGER_AXES = {AXIS_TRIGGERLEFT: 2, AXIS_TRIGGERRIGHT: 5}
XBOX_DPAD_X, XBOX_DPAD_Y = 6, 7
XBOX_AXES = 8
"""joy_node's axes: LX LY LT RX RY RT, then the D-pad as a hat: X (left +1), Y (up +1)."""


@dataclass(frozen=True)
class AxisChange:
    """Axis `index` now reads `value`; `immediate` ones (hats, D-pad) go out like buttons."""

    index: int
    value: float
    immediate: bool = False


@dataclass(frozen=True)
class ButtonChange:
    """Button `index` went down (`pressed`) or up."""

    index: int
    pressed: bool


Change = AxisChange | ButtonChange
ReadInt = Callable[[int], int]


class PadLayout(ABC):
    """The published order of one opened device."""

    name: str
    """How the order is called in log lines."""
    controller_events: bool
    """Reads SDL's GameController events (True) or its raw Joystick events (False)."""
    n_axes: int
    n_buttons: int

    def __init__(self, scale: AxisScale) -> None:
        self.scale = scale

    @abstractmethod
    def initial_axes(self, axis: ReadInt, button: ReadInt, hat: ReadInt) -> list[float]:
        """Return the published axes of the device's state now (readers take an SDL index)."""

    def axis(self, source: int, raw: int) -> list[Change]:
        """Return the changes SDL axis `source` reading `raw` makes."""
        return []

    def button(self, source: int, pressed: bool) -> list[Change]:
        """Return the changes SDL button `source` going down or up makes."""
        return []

    def hat(self, source: int, value: int) -> list[Change]:
        """Return the changes SDL hat `source` reading `value` (SDL_HAT_* bits) makes."""
        return []


class XboxLayout(PadLayout):
    """joy_node's Xbox-on-Linux order from a GameController (triggers +1 released, -1 pressed)."""

    name = "joy_node's Xbox order"
    controller_events = True
    n_axes = XBOX_AXES
    n_buttons = len(XBOX_BUTTONS)

    def __init__(self, scale: AxisScale) -> None:
        super().__init__(scale)
        self._slot = {source: slot for slot, source in enumerate(XBOX_BUTTONS)}
        self._dpad: set[int] = set()

    def _value(self, source: int, raw: int) -> float:
        if source in XBOX_TRIGGER_AXES:
            return self.scale(trigger_to_int16(raw))
        return self.scale(raw)

    def _dpad_axes(self) -> tuple[float, float]:
        pressed = self._dpad
        x = float(BUTTON_DPAD_LEFT in pressed) - float(BUTTON_DPAD_RIGHT in pressed)
        y = float(BUTTON_DPAD_UP in pressed) - float(BUTTON_DPAD_DOWN in pressed)
        return x, y

    def initial_axes(self, axis: ReadInt, button: ReadInt, hat: ReadInt) -> list[float]:
        """Return LX LY LT RX RY RT and the D-pad pair as the controller reads now."""
        values = [0.0] * XBOX_AXES
        for source, slot in (*XBOX_STICK_AXES.items(), *XBOX_TRIGGER_AXES.items()):
            values[slot] = self._value(source, axis(source))
        dpad = (BUTTON_DPAD_UP, BUTTON_DPAD_DOWN, BUTTON_DPAD_LEFT, BUTTON_DPAD_RIGHT)
        self._dpad = {b for b in dpad if button(b)}
        values[XBOX_DPAD_X], values[XBOX_DPAD_Y] = self._dpad_axes()
        return values

    def axis(self, source: int, raw: int) -> list[Change]:
        """Return the slot of a stick or trigger (the controller's other axes have none)."""
        slot = XBOX_STICK_AXES.get(source, XBOX_TRIGGER_AXES.get(source))
        return [] if slot is None else [AxisChange(slot, self._value(source, raw))]

    def button(self, source: int, pressed: bool) -> list[Change]:
        """Return a button of the Xbox order, or the D-pad axis a D-pad button moves."""
        if source in self._slot:
            return [ButtonChange(self._slot[source], pressed)]
        if source in (BUTTON_DPAD_LEFT, BUTTON_DPAD_RIGHT, BUTTON_DPAD_UP, BUTTON_DPAD_DOWN):
            if pressed:
                self._dpad.add(source)
            else:
                self._dpad.discard(source)
            x, y = self._dpad_axes()
            slot, value = ((XBOX_DPAD_X, x) if source in (BUTTON_DPAD_LEFT, BUTTON_DPAD_RIGHT)
                           else (XBOX_DPAD_Y, y))
            return [AxisChange(slot, value, immediate=True)]
        return []  # MISC1, paddles, touchpad: no slot in joy_node's Xbox order


class GameControllerLayout(PadLayout):
    """game_controller_node's order: SDL's enums, every axis scaled alike (triggers 0 → -1)."""

    name = "the GameController order"
    controller_events = True
    n_axes = CONTROLLER_AXES
    n_buttons = CONTROLLER_BUTTONS

    def initial_axes(self, axis: ReadInt, button: ReadInt, hat: ReadInt) -> list[float]:
        """Return the six controller axes as they read now."""
        return [self.scale(axis(a)) for a in range(CONTROLLER_AXES)]

    def axis(self, source: int, raw: int) -> list[Change]:
        """Return the axis of the same number."""
        return [AxisChange(source, self.scale(raw))] if 0 <= source < CONTROLLER_AXES else []

    def button(self, source: int, pressed: bool) -> list[Change]:
        """Return the button of the same number."""
        return [ButtonChange(source, pressed)] if 0 <= source < CONTROLLER_BUTTONS else []


class JoystickLayout(PadLayout):
    """SDL's raw Joystick order of a device without a GameController mapping."""

    name = "the raw SDL Joystick order (no GameController mapping)"
    controller_events = False

    def __init__(self, scale: AxisScale, n_axes: int, n_hats: int, n_buttons: int) -> None:
        super().__init__(scale)
        self.n_real_axes = n_axes
        self.n_hats = n_hats
        self.n_axes = n_axes + 2 * n_hats
        self.n_buttons = n_buttons

    def initial_axes(self, axis: ReadInt, button: ReadInt, hat: ReadInt) -> list[float]:
        """Return the device's axes, then each hat's (x, y) pair."""
        values = [self.scale(axis(a)) for a in range(self.n_real_axes)]
        for h in range(self.n_hats):
            values.extend(hat_axes(hat(h)))
        return values

    def axis(self, source: int, raw: int) -> list[Change]:
        """Return the axis of the same number."""
        if not 0 <= source < self.n_real_axes:
            return []
        return [AxisChange(source, self.scale(raw))]

    def button(self, source: int, pressed: bool) -> list[Change]:
        """Return the button of the same number."""
        return [ButtonChange(source, pressed)] if 0 <= source < self.n_buttons else []

    def hat(self, source: int, value: int) -> list[Change]:
        """Return the hat's two axes after the real ones."""
        if not 0 <= source < self.n_hats:
            return []
        first = self.n_real_axes + 2 * source
        x, y = hat_axes(value)
        return [AxisChange(first, x, immediate=True), AxisChange(first + 1, y, immediate=True)]
