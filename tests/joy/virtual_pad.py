"""SDL's virtual joysticks as test pads: attached, moved and unplugged from the test's process.

Virtual pads exist only in the process that makes them, so the node under test runs in this
process too, reading them through the same SDL loop a real pad would go through.
"""

from __future__ import annotations

import ctypes
from typing import Any

from ar4sim.joy.sdl import load_sdl, sdl_error


class VirtualPad:
    """One attached virtual pad; a GameController (SDL maps it itself) or a raw joystick."""

    def __init__(self, name: str, controller: bool = True, axes: int = 6, buttons: int = 21,
                 hats: int = 0) -> None:
        sdl = load_sdl()
        self.sdl = sdl
        desc = sdl.SDL_VirtualJoystickDesc()
        desc.version = sdl.SDL_VIRTUAL_JOYSTICK_DESC_VERSION
        desc.type = (sdl.SDL_JOYSTICK_TYPE_GAMECONTROLLER if controller
                     else sdl.SDL_JOYSTICK_TYPE_UNKNOWN)
        desc.naxes, desc.nbuttons, desc.nhats = axes, buttons, hats
        desc.name = name.encode()
        self.rumbles: list[tuple[int, int]] = []
        rumble_type = dict(desc._fields_)["Rumble"]
        # Kept on self: SDL calls it later, from the loop's thread.
        self._on_rumble = rumble_type(self._rumble)
        desc.Rumble = self._on_rumble
        self._desc = desc
        index = sdl.SDL_JoystickAttachVirtualEx(ctypes.byref(desc))
        if index < 0:
            raise RuntimeError(f"SDL cannot attach a virtual joystick: {sdl_error(sdl)}")
        self.instance = sdl.SDL_JoystickGetDeviceInstanceID(index)
        # The test's own handle: setting a virtual value needs the joystick open.
        self.joystick = sdl.SDL_JoystickOpen(index)
        self.attached = True

    def _rumble(self, userdata: Any, low: int, high: int) -> int:
        self.rumbles.append((low, high))
        return 0

    def axis(self, axis: int, value: int) -> None:
        """Set joystick axis `axis` (a GameController's axis of that number) to int16 `value`."""
        assert self.sdl.SDL_JoystickSetVirtualAxis(self.joystick, axis, value) == 0

    def button(self, button: int, pressed: bool) -> None:
        """Press or release joystick button `button`."""
        assert self.sdl.SDL_JoystickSetVirtualButton(self.joystick, button, int(pressed)) == 0

    def hat(self, hat: int, value: int) -> None:
        """Set hat `hat` to SDL_HAT_* bits `value`."""
        assert self.sdl.SDL_JoystickSetVirtualHat(self.joystick, hat, value) == 0

    def detach(self) -> None:
        """Unplug the pad (idempotent)."""
        if not self.attached:
            return
        sdl = self.sdl
        for index in range(sdl.SDL_NumJoysticks()):
            if sdl.SDL_JoystickGetDeviceInstanceID(index) == self.instance:
                sdl.SDL_JoystickDetachVirtual(index)
                break
        sdl.SDL_JoystickClose(self.joystick)
        self.attached = False
