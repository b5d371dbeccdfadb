"""joy_node's parameters, checked once when built (joy 3.3.0's names and defaults)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ar4sim.joy.errors import JoyParameterError

AUTOREPEAT_MAX_HZ = 1000.0


@dataclass(frozen=True)
class JoyParameters:
    """What the node reads from its parameters; a bad value raises JoyParameterError."""

    device_id: int = 0
    """SDL's device index of the pad to open (0 = the first SDL lists)."""
    device_name: str = ""
    """When set, the pad whose name is exactly this, whatever its index."""
    deadzone: float = 0.05
    """Fraction of a stick's travel around the centre that reads as 0, in [0, 1]."""
    autorepeat_rate: float = 20.0
    """Hz at which the last state is published again while idle; 0 = on change only."""
    sticky_buttons: bool = False
    """A press toggles a button's 0/1; releases are ignored."""
    coalesce_interval_ms: int = 1
    """Milliseconds an axis change waits, so that changes close together go out as one message."""

    def __post_init__(self) -> None:
        _require_int("device_id", self.device_id, "an integer >= 0 (SDL's device index)")
        if self.device_id < 0:
            _refuse("device_id", self.device_id, "an integer >= 0 (SDL's device index)")
        if not isinstance(self.device_name, str):
            _refuse("device_name", self.device_name, "a string (empty: use device_id)")
        _require_range("deadzone", self.deadzone, 0.0, 1.0, "a fraction of the stick's travel")
        _require_range("autorepeat_rate", self.autorepeat_rate, 0.0, AUTOREPEAT_MAX_HZ,
                       "Hz; 0 publishes on change only")
        if not isinstance(self.sticky_buttons, bool):
            _refuse("sticky_buttons", self.sticky_buttons, "true or false")
        _require_int("coalesce_interval_ms", self.coalesce_interval_ms, "an integer >= 0 (ms)")
        if self.coalesce_interval_ms < 0:
            _refuse("coalesce_interval_ms", self.coalesce_interval_ms, "an integer >= 0 (ms)")

    @property
    def autorepeat_period_s(self) -> float | None:
        """Return the seconds between repeats while idle, or None when autorepeat is off."""
        return 1.0 / self.autorepeat_rate if self.autorepeat_rate > 0.0 else None

    @property
    def coalesce_interval_s(self) -> float:
        """Return the coalesce interval in seconds."""
        return self.coalesce_interval_ms / 1000.0


def _refuse(name: str, value: object, valid: str) -> None:
    raise JoyParameterError(f"parameter '{name}' = {value!r} is not valid: it must be {valid}")


def _require_int(name: str, value: object, valid: str) -> None:
    # bool is an int to Python, but `device_id:=true` is a mistake, not device 1.
    if isinstance(value, bool) or not isinstance(value, int):
        _refuse(name, value, valid)


def _require_range(name: str, value: object, low: float, high: float, meaning: str) -> None:
    valid = f"a number in [{low:g}, {high:g}] ({meaning})"
    if isinstance(value, bool) or not isinstance(value, int | float):
        _refuse(name, value, valid)
    number = float(value)  # type: ignore[arg-type]
    if math.isnan(number) or not low <= number <= high:
        _refuse(name, value, valid)
