"""One node's pad: find it, open it, follow it through unplug and replug, publish its state.

It runs on the SDL loop's thread (`ar4sim.joy.sdl`). What the node gets is two callbacks:
`publish(axes, buttons)` when a message is due and `log(level, text)` for its log lines.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from enum import Enum
from typing import Any

from ar4sim.joy.layout import (
    ButtonChange,
    Change,
    GameControllerLayout,
    JoystickLayout,
    PadLayout,
    XboxLayout,
)
from ar4sim.joy.parameters import JoyParameters
from ar4sim.joy.scaling import AxisScale
from ar4sim.joy.sdl import PadEvent, sdl_error
from ar4sim.joy.timing import PublishTiming

RUMBLE_MS = 1000
"""How long one rumble message lasts; send it again to keep it going, intensity 0 stops it."""
TYPE_RUMBLE = 1
"""sensor_msgs/JoyFeedback's TYPE_RUMBLE."""

Publish = Callable[[list[float], list[int]], None]
Log = Callable[[int, str], None]


class Flavour(Enum):
    """Which executable reads the pad, and so which order it publishes."""

    JOY_NODE = "joy_node"
    GAME_CONTROLLER_NODE = "game_controller_node"


def rumble_request(kind: int, feedback_id: int, intensity: float) -> tuple[float | None, str]:
    """Return (intensity to play, "") for a JoyFeedback joy acts on, else (None, why not)."""
    if kind != TYPE_RUMBLE:
        return None, f"feedback type {kind} is not TYPE_RUMBLE ({TYPE_RUMBLE}); ignored"
    if feedback_id != 0:
        return None, f"rumble id {feedback_id} is not 0, the only rumble a pad has; ignored"
    if not 0.0 <= intensity <= 1.0:
        return None, f"rumble intensity {intensity:g} is outside [0, 1]; ignored"
    return intensity, ""


class PadReader:
    """The pad one node publishes (see `ar4sim.joy.sdl.Reader` for when each method runs)."""

    def __init__(self, params: JoyParameters, flavour: Flavour, publish: Publish,
                 log: Log) -> None:
        self.params = params
        self.flavour = flavour
        self.timing = PublishTiming(params)
        self._scale = AxisScale(params.deadzone)
        self._publish = publish
        self._log = log
        self._sdl: Any = None
        self._controller: Any = None  # SDL_GameController*, where opened as one
        self._joystick: Any = None  # SDL_Joystick*, always, while open
        self._instance = -1
        self._layout: PadLayout | None = None
        self._name = ""
        self._device_index = -1
        self._waiting = ""  # the reason last logged for waiting, so it is logged once
        self._rumble_warned = False

    # -- the loop's side ------------------------------------------------------------------------

    def start(self, sdl: Any, now_s: float) -> None:
        """Open the pad where it is there already; else say what is awaited."""
        self._sdl = sdl
        self._try_open(now_s)

    def handle(self, event: PadEvent, now_s: float) -> None:
        """Take one SDL event: a device coming or going, or an input of the open pad."""
        if event.kind == "added":
            if self._joystick is None:
                self._try_open(now_s)
            return
        if self._joystick is None or event.which != self._instance:
            return
        if event.kind == "removed":
            self._log(logging.WARNING,
                      f"joystick '{self._name}' (device_id {self._device_index}) was unplugged;"
                      " waiting for one to be plugged in")
            self._close()
            self._waiting = "unplugged"
            return
        layout = self._layout
        assert layout is not None
        changes: list[Change] = []
        if layout.controller_events:
            if event.kind == "pad_axis":
                changes = layout.axis(event.number, event.value)
            elif event.kind == "pad_button":
                changes = layout.button(event.number, bool(event.value))
        elif event.kind == "joy_axis":
            changes = layout.axis(event.number, event.value)
        elif event.kind == "joy_button":
            changes = layout.button(event.number, bool(event.value))
        elif event.kind == "joy_hat":
            changes = layout.hat(event.number, event.value)
        self._apply(changes, now_s)

    def tick(self, now_s: float) -> None:
        """Publish a coalesced change or an autorepeat that is due."""
        if self.timing.poll(now_s):
            self._send()

    def deadline_s(self) -> float | None:
        """Return when `tick` next publishes."""
        return self.timing.deadline_s()

    def stop(self) -> None:
        """Close the pad (the node is going)."""
        self._close()

    def rumble(self, intensity: float) -> None:
        """Play rumble at `intensity` (0..1) for RUMBLE_MS on the open pad."""
        if self._joystick is None:
            self._log(logging.DEBUG, "rumble requested with no joystick open; ignored")
            return
        sdl = self._sdl
        strength = round(intensity * 0xFFFF)
        if self._controller is not None:
            code = sdl.SDL_GameControllerRumble(self._controller, strength, strength, RUMBLE_MS)
        else:
            code = sdl.SDL_JoystickRumble(self._joystick, strength, strength, RUMBLE_MS)
        if code < 0 and not self._rumble_warned:
            self._rumble_warned = True
            self._log(logging.WARNING,
                      f"joystick '{self._name}' cannot rumble: {sdl_error(sdl)}")

    # -- the device -----------------------------------------------------------------------------

    def _wait(self, level: int, reason: str) -> None:
        if reason != self._waiting:
            self._waiting = reason
            self._log(level, f"{reason}; waiting for one to be plugged in")

    def _names(self, index: int) -> list[str]:
        sdl = self._sdl
        names = [sdl.SDL_JoystickNameForIndex(index)]
        if sdl.SDL_IsGameController(index):
            names.append(sdl.SDL_GameControllerNameForIndex(index))
        return [n.decode(errors="replace") for n in names if n]

    def _find(self) -> int | None:
        sdl = self._sdl
        count = sdl.SDL_NumJoysticks()
        if count < 0:
            self._wait(logging.WARNING, f"SDL cannot list joysticks ({sdl_error(sdl)})")
            return None
        seen = ", ".join(f"{i}: '{(self._names(i) or ['?'])[0]}'" for i in range(count))
        sees = f"SDL sees {count} joystick{'' if count == 1 else 's'}" + (
            f": {seen}" if count else "")
        wanted = self.params.device_name
        if wanted:
            for index in range(count):
                if wanted in self._names(index):
                    return index
            self._wait(logging.WARNING, f"no joystick named '{wanted}' ({sees})")
            return None
        if self.params.device_id >= count:
            self._wait(logging.INFO, f"no joystick at device_id {self.params.device_id} ({sees})")
            return None
        return self.params.device_id

    def _try_open(self, now_s: float) -> None:
        index = self._find()
        if index is None:
            return
        sdl = self._sdl
        name = (self._names(index) or [f"joystick {index}"])[0]
        as_controller = bool(sdl.SDL_IsGameController(index))
        if self.flavour is Flavour.GAME_CONTROLLER_NODE and not as_controller:
            self._wait(logging.WARNING,
                       f"joystick '{name}' at device_id {index} has no GameController mapping "
                       "in SDL (game_controller_node needs one; joy_node reads it raw)")
            return
        if as_controller:
            controller = sdl.SDL_GameControllerOpen(index)
            joystick = sdl.SDL_GameControllerGetJoystick(controller) if controller else None
        else:
            controller = None
            joystick = sdl.SDL_JoystickOpen(index)
        if not joystick:
            self._wait(logging.WARNING,
                       f"joystick '{name}' at device_id {index} cannot be opened "
                       f"({sdl_error(sdl)})")
            return
        layout, axis, button, hat = self._layout_of(controller, joystick)
        self._controller, self._joystick = controller, joystick
        self._instance = sdl.SDL_JoystickInstanceID(joystick)
        self._layout, self._name, self._device_index = layout, name, index
        self._waiting = ""
        self._rumble_warned = False
        self.timing.open(layout.initial_axes(axis, button, hat), layout.n_buttons, now_s)
        self._log(logging.INFO,
                  f"Opened joystick: {name} (device_id {index}), publishing {layout.name}: "
                  f"{layout.n_axes} axes, {layout.n_buttons} buttons. "
                  f"deadzone: {self.params.deadzone:g}")

    def _layout_of(self, controller: Any, joystick: Any) -> tuple[
            PadLayout, Callable[[int], int], Callable[[int], int], Callable[[int], int]]:
        sdl = self._sdl
        if controller is not None:
            layout: PadLayout = (XboxLayout(self._scale) if self.flavour is Flavour.JOY_NODE
                                 else GameControllerLayout(self._scale))
            return (layout,
                    lambda a: int(sdl.SDL_GameControllerGetAxis(controller, a)),
                    lambda b: int(sdl.SDL_GameControllerGetButton(controller, b)),
                    lambda h: 0)
        counts = (sdl.SDL_JoystickNumAxes(joystick), sdl.SDL_JoystickNumHats(joystick),
                  sdl.SDL_JoystickNumButtons(joystick))
        n_axes, n_hats, n_buttons = (max(0, int(c)) for c in counts)
        return (JoystickLayout(self._scale, n_axes, n_hats, n_buttons),
                lambda a: int(sdl.SDL_JoystickGetAxis(joystick, a)),
                lambda b: int(sdl.SDL_JoystickGetButton(joystick, b)),
                lambda h: int(sdl.SDL_JoystickGetHat(joystick, h)))

    def _close(self) -> None:
        sdl = self._sdl
        if self._controller is not None:
            sdl.SDL_GameControllerClose(self._controller)
        elif self._joystick is not None:
            sdl.SDL_JoystickClose(self._joystick)
        self._controller = self._joystick = self._layout = None
        self._instance = -1
        self.timing.close()

    def _apply(self, changes: list[Change], now_s: float) -> None:
        publish = False
        for change in changes:
            if isinstance(change, ButtonChange):
                publish |= self.timing.button(change.index, change.pressed, now_s)
            else:
                publish |= self.timing.axis(change.index, change.value, now_s, change.immediate)
        if publish:
            self._send()

    def _send(self) -> None:
        self._publish(list(self.timing.axes), list(self.timing.buttons))
