"""When joy publishes: the pad's state and the decision to send it, with time passed in.

Buttons go out at once; an axis change waits the coalesce interval so that a stick's burst of
events makes one message; while nothing happens the last state is repeated every 1/rate. Nothing
is published while no device is open. Every method that can publish returns True when the caller
should send `axes`/`buttons` now (the machine then counts it as sent at `now_s`).
"""

from __future__ import annotations

from collections.abc import Sequence

from ar4sim.joy.parameters import JoyParameters


class PublishTiming:
    """The state one joy node publishes and when (times in seconds of a steady clock)."""

    def __init__(self, params: JoyParameters) -> None:
        self.params = params
        self.axes: list[float] = []
        self.buttons: list[int] = []
        self.is_open = False
        self._pending_since_s: float | None = None
        self._last_publish_s = 0.0

    def open(self, axes: Sequence[float], n_buttons: int, now_s: float) -> None:
        """Start publishing a device with these initial axes and `n_buttons` released buttons."""
        self.axes = [float(a) for a in axes]
        self.buttons = [0] * n_buttons
        self.is_open = True
        self._pending_since_s = None
        # The first repeat comes one period after the device appears, as after any publish.
        self._last_publish_s = now_s

    def close(self) -> None:
        """Stop publishing: the device is gone; its arrays are emptied."""
        self.axes = []
        self.buttons = []
        self.is_open = False
        self._pending_since_s = None

    def button(self, index: int, pressed: bool, now_s: float) -> bool:
        """Take a press or release of button `index`."""
        if not self.is_open or not 0 <= index < len(self.buttons):
            return False
        if self.params.sticky_buttons:
            if not pressed:
                return False  # sticky: the release does not undo the press
            self.buttons[index] = 1 - self.buttons[index]
        else:
            self.buttons[index] = 1 if pressed else 0
        return self._sent(now_s)

    def axis(self, index: int, value: float, now_s: float, immediate: bool = False) -> bool:
        """Take axis `index`'s new value; `immediate` for hat/D-pad axes, sent like buttons."""
        if not self.is_open or not 0 <= index < len(self.axes):
            return False
        if self.axes[index] == value:
            return False
        self.axes[index] = value
        if immediate or self.params.coalesce_interval_ms == 0:
            return self._sent(now_s)
        if self._pending_since_s is None:
            self._pending_since_s = now_s
            return False
        return self.poll(now_s)

    def poll(self, now_s: float) -> bool:
        """Return whether a coalesced change or an autorepeat is due at `now_s`."""
        due = self.deadline_s()
        if due is None or now_s < due:
            return False
        return self._sent(now_s)

    def deadline_s(self) -> float | None:
        """Return when `poll` next publishes; None while nothing is (no device, no repeat)."""
        if not self.is_open:
            return None
        due = []
        if self._pending_since_s is not None:
            due.append(self._pending_since_s + self.params.coalesce_interval_s)
        period = self.params.autorepeat_period_s
        if period is not None:
            due.append(self._last_publish_s + period)
        return min(due) if due else None

    def _sent(self, now_s: float) -> bool:
        self._pending_since_s = None  # what was pending is in this message
        self._last_publish_s = now_s
        return True
