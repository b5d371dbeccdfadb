"""Rate: sleep so that a loop runs at a fixed frequency of a node's clock."""

from __future__ import annotations

import threading

from ar4sim.graph.clock import Clock
from ar4sim.graph.errors import GraphError


class Rate:
    """Keep a loop at `frequency_hz` on `clock` (sim time included)."""

    def __init__(self, frequency_hz: float, clock: Clock, stop: threading.Event | None = None):
        if not frequency_hz > 0:
            raise GraphError(f"a Rate needs a frequency > 0 Hz, got {frequency_hz!r}")
        self.period_ns = round(1e9 / frequency_hz)
        self._clock = clock
        self._stop = stop
        self._next_ns = clock.now_ns() + self.period_ns

    def sleep(self) -> bool:
        """Sleep until the next period starts; return False when stopped first."""
        ok = self._clock.sleep_until_ns(self._next_ns, self._stop)
        now = self._clock.now_ns()
        self._next_ns += self.period_ns
        if self._next_ns <= now:  # fell behind: start afresh rather than burst
            self._next_ns = now + self.period_ns
        return ok

    def destroy(self) -> None:
        """Release the rate (nothing to free; kept for rclpy's API)."""
