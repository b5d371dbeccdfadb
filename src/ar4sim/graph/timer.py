"""Timers: call a callback once per period of a node's clock, sim time included."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.clock import Clock, ClockType
from ar4sim.graph.errors import GraphError

if TYPE_CHECKING:
    from ar4sim.graph.node import Node


class Timer:
    """A periodic callback, run by the executor of its node."""

    def __init__(
        self,
        node: Node,
        period_s: float,
        callback: Callable[[], Any],
        clock: Clock,
        callback_group: CallbackGroup,
        autostart: bool = True,
    ) -> None:
        if not period_s > 0:
            raise GraphError(f"a timer period must be > 0 s, got {period_s!r}")
        self.node = node
        self.callback = callback
        self.callback_group = callback_group
        self.clock = clock
        self.timer_period_ns = round(period_s * 1e9)
        self._lock = threading.Lock()
        self._canceled = not autostart
        self._next_ns = clock.now_ns() + self.timer_period_ns
        self.call_count = 0
        clock.add_jump_callback(self._on_jump)

    def _on_jump(self, previous_ns: int, new_ns: int) -> None:
        if new_ns < previous_ns:  # time went back (sim reset): start the period afresh
            with self._lock:
                self._next_ns = new_ns + self.timer_period_ns
        # Only a due timer wakes the executor: /clock may tick far faster than the period.
        if not self._canceled and new_ns >= self._next_ns:
            self.node._notify(self)
        elif not self.clock.ros_time_is_active:
            self.node._notify(None)  # back on the host's time: the executor recomputes its wait

    @property
    def is_sim_driven(self) -> bool:
        """Return whether the clock follows /clock, so only a jump can make this ready."""
        return self.clock.clock_type == ClockType.ROS_TIME and self.clock.ros_time_is_active

    def wall_s_until_ready(self) -> float | None:
        """Return seconds until due on the host's time, or None when canceled or sim-driven."""
        if self._canceled or self.is_sim_driven:
            return None
        return max(0.0, (self._next_ns - self.clock.now_ns()) / 1e9)

    def is_ready(self) -> bool:
        """Return whether a period has elapsed."""
        return not self._canceled and self.clock.now_ns() >= self._next_ns

    def _take(self) -> Callable[[], Any] | None:
        with self._lock:
            now = self.clock.now_ns()
            if self._canceled or now < self._next_ns:
                return None
            # Skip the periods that were missed instead of calling back in a burst.
            missed = (now - self._next_ns) // self.timer_period_ns + 1
            self._next_ns += missed * self.timer_period_ns
            self.call_count += 1
        return self.callback

    def _pending(self) -> int:
        return 1 if self.is_ready() else 0

    def time_until_next_call(self) -> int | None:
        """Return nanoseconds until the next call, or None when canceled."""
        if self._canceled:
            return None
        return self._next_ns - self.clock.now_ns()

    def cancel(self) -> None:
        """Stop calling back until `reset`."""
        self._canceled = True

    def is_canceled(self) -> bool:
        """Return whether the timer is canceled."""
        return self._canceled

    def reset(self) -> None:
        """Restart the period from now (and un-cancel)."""
        with self._lock:
            self._next_ns = self.clock.now_ns() + self.timer_period_ns
            self._canceled = False
        self.node._notify(self)

    def destroy(self) -> None:
        """Cancel the timer and detach it from its node."""
        self.cancel()
        self.clock.remove_jump_callback(self._on_jump)
        self.node._remove_timer(self)
