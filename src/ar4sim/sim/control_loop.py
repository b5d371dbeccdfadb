"""Drives a controller manager's read → update → write cycle at its update rate, in sim time.

A ControlLoop is a BEFORE_STEP hook of the world: on the first step at or after each period
boundary it calls `cycle(time_s, period_s)`, with `period_s` the simulated time since the last
cycle (Gazebo's gz_ros2_control does the same). Integer nanoseconds keep the schedule exact: a
60 Hz loop on a 1 ms world runs on the steps nearest to each 16.67 ms boundary, never drifting.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

from ar4sim.sim.errors import SimError
from ar4sim.sim.world import NS_PER_S, World

Cycle = Callable[[float, float], object]


class ControlLoop:
    """Calls `cycle` at `update_rate_hz` as the world steps; keeps what `cycle` last returned."""

    def __init__(self, cycle: Cycle, update_rate_hz: float, name: str = "controller_manager"):
        if not update_rate_hz > 0:
            raise SimError(
                f"{name}: update_rate must be > 0 Hz, got {update_rate_hz} "
                "(set controller_manager.ros__parameters.update_rate)"
            )
        self.name = name
        self.update_rate_hz = float(update_rate_hz)
        rate = Fraction(update_rate_hz).limit_denominator(1_000_000)
        # Boundary i lies at i · _ns_per_count // _count_per_period ns: plain ints, because a
        # Fraction's numerator and denominator are Python properties, read every cycle.
        self._ns_per_count = NS_PER_S * rate.denominator
        self._count_per_period = rate.numerator
        self._cycle = cycle
        self._count = 0
        self._next_index = 0
        self._start_ns = 0
        self._last_ns: int | None = None
        self._next_ns = 0
        self.last_result: object = None

    @property
    def cycles(self) -> int:
        """Return how many cycles ran since the start (or the last reset)."""
        return self._count

    def next_due_ns(self) -> int:
        """Return the world time of the next cycle (the world may step up to it in one go)."""
        return self._next_ns

    def _boundary_ns(self, index: int) -> int:
        """Return the time of period boundary `index`, counted from the first cycle."""
        return self._start_ns + (index * self._ns_per_count) // self._count_per_period

    def __call__(self, world: World) -> None:
        """Run one cycle if a period boundary has been reached (the world's BEFORE_STEP hook)."""
        now_ns = world.time_ns
        if now_ns < self._next_ns:  # most steps (0 before the first cycle and after a reset)
            return
        if self._last_ns is None:
            self._start_ns = now_ns
        period_ns = 0 if self._last_ns is None else now_ns - self._last_ns
        self._last_ns = now_ns
        self._count += 1
        # A world stepped in one big jump runs one cycle, not a burst to catch up.
        boundary_ns = self._boundary_ns(self._next_index)
        while boundary_ns <= now_ns:
            self._next_index += 1
            boundary_ns = self._boundary_ns(self._next_index)
        self._next_ns = boundary_ns
        self.last_result = self._cycle(now_ns / NS_PER_S, period_ns / NS_PER_S)

    def reset(self, world: World | None = None) -> None:
        """Start the schedule over (after a world reset: the clock went back to zero)."""
        self._count = 0
        self._next_index = 0
        self._last_ns = None
        self._start_ns = 0
        self._next_ns = 0
