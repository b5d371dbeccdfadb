"""The root of every error the joy package raises: a parameter or an SDL it cannot work with."""

from __future__ import annotations


class JoyError(Exception):
    """The joystick driver cannot start: what was wrong, and what is valid."""


class JoyParameterError(JoyError, ValueError):
    """A joy parameter out of its range or of the wrong type: its name, the value, the range."""


class SdlUnavailableError(JoyError, RuntimeError):
    """SDL2 (PySDL2 and its library) cannot be loaded or initialised in this process."""
