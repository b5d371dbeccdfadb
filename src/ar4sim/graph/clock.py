"""Time, Duration and the clocks of a node: system, steady, and ROS time that may follow /clock."""

from __future__ import annotations

import functools
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from enum import IntEnum
from typing import Any

from ar4sim.graph.errors import GraphError

_NS = 1_000_000_000


class ClockType(IntEnum):
    """Which time a clock tells (values as in rcl)."""

    ROS_TIME = 1
    SYSTEM_TIME = 2
    STEADY_TIME = 3


@functools.lru_cache(maxsize=1)
def _time_msg_class() -> Any:
    from ar4sim.msgs import default_store

    return default_store().message("builtin_interfaces/msg/Time")


@functools.lru_cache(maxsize=1)
def _duration_msg_class() -> Any:
    from ar4sim.msgs import default_store

    return default_store().message("builtin_interfaces/msg/Duration")


@dataclass(frozen=True, order=True)
class Duration:
    """A span of time in integer nanoseconds."""

    nanoseconds: int = 0

    @classmethod
    def from_seconds(cls, seconds: float) -> Duration:
        """Return the duration of `seconds` seconds."""
        return cls(round(seconds * _NS))

    @classmethod
    def from_msg(cls, msg: Any) -> Duration:
        """Return the duration a builtin_interfaces/msg/Duration holds."""
        return cls(int(msg.sec) * _NS + int(msg.nanosec))

    def to_seconds(self) -> float:
        """Return the duration in seconds."""
        return self.nanoseconds / _NS

    def to_msg(self) -> Any:
        """Return a builtin_interfaces/msg/Duration."""
        sec, nanosec = divmod(self.nanoseconds, _NS)
        return _duration_msg_class()(sec=sec, nanosec=nanosec)

    def __add__(self, other: Duration) -> Duration:
        return Duration(self.nanoseconds + other.nanoseconds)

    def __sub__(self, other: Duration) -> Duration:
        return Duration(self.nanoseconds - other.nanoseconds)


@dataclass(frozen=True)
class Time:
    """A point in time of one clock type, in integer nanoseconds since its epoch."""

    nanoseconds: int = 0
    clock_type: ClockType = ClockType.SYSTEM_TIME

    @classmethod
    def from_msg(cls, msg: Any, clock_type: ClockType = ClockType.ROS_TIME) -> Time:
        """Return the time a builtin_interfaces/msg/Time holds."""
        return cls(int(msg.sec) * _NS + int(msg.nanosec), clock_type)

    def seconds_nanoseconds(self) -> tuple[int, int]:
        """Return (seconds, nanoseconds within the second)."""
        sec, nsec = divmod(self.nanoseconds, _NS)
        return sec, nsec

    def to_msg(self) -> Any:
        """Return a builtin_interfaces/msg/Time."""
        sec, nanosec = self.seconds_nanoseconds()
        return _time_msg_class()(sec=sec, nanosec=nanosec)

    def _check(self, other: Time) -> None:
        if other.clock_type != self.clock_type:
            raise GraphError(
                f"cannot compare or subtract times of clock types {self.clock_type.name} "
                f"and {other.clock_type.name}"
            )

    def __add__(self, other: Duration) -> Time:
        return Time(self.nanoseconds + other.nanoseconds, self.clock_type)

    def __sub__(self, other: Any) -> Any:
        if isinstance(other, Time):
            self._check(other)
            return Duration(self.nanoseconds - other.nanoseconds)
        return Time(self.nanoseconds - other.nanoseconds, self.clock_type)

    def __lt__(self, other: Time) -> bool:
        self._check(other)
        return self.nanoseconds < other.nanoseconds

    def __le__(self, other: Time) -> bool:
        self._check(other)
        return self.nanoseconds <= other.nanoseconds

    def __gt__(self, other: Time) -> bool:
        self._check(other)
        return self.nanoseconds > other.nanoseconds

    def __ge__(self, other: Time) -> bool:
        self._check(other)
        return self.nanoseconds >= other.nanoseconds


JumpCallback = Callable[[int, int], None]
"""Called with (previous ns, new ns) after a ROS clock's time changed by an override."""


class Clock:
    """A clock of one type; ROS time may be overridden by /clock (sim time)."""

    def __init__(self, clock_type: ClockType = ClockType.SYSTEM_TIME) -> None:
        self.clock_type = ClockType(clock_type)
        self._override_ns: int | None = None
        self._changed = threading.Condition()
        self._sleepers = 0
        """Threads in `sleep_until_ns` on sim time: only they need a notification per tick."""
        self._jump_callbacks: tuple[JumpCallback, ...] = ()

    @property
    def ros_time_is_active(self) -> bool:
        """Return whether this ROS clock follows an override (sim time) instead of the host."""
        return self._override_ns is not None

    def now_ns(self) -> int:
        """Return the current time in nanoseconds."""
        override = self._override_ns
        if override is not None:
            return override
        if self.clock_type == ClockType.STEADY_TIME:
            return time.monotonic_ns()
        return time.time_ns()

    def now(self) -> Time:
        """Return the current time."""
        return Time(self.now_ns(), self.clock_type)

    def set_ros_time_override(self, nanoseconds: int) -> None:
        """Make this ROS clock read `nanoseconds` (and wake what waits on it)."""
        if self.clock_type != ClockType.ROS_TIME:
            raise GraphError(
                f"only a ROS_TIME clock can follow sim time, not {self.clock_type.name}"
            )
        # Every sim-time node of a process gets each /clock tick: this runs often, so the
        # condition is taken only when someone sleeps on it.
        previous = self._override_ns
        if previous is None:
            previous = self.now_ns()
        self._override_ns = nanoseconds
        if self._sleepers:
            with self._changed:
                self._changed.notify_all()
        for callback in self._jump_callbacks:
            callback(previous, nanoseconds)

    def enable_ros_time_override(self, start_ns: int = 0) -> None:
        """Switch this ROS clock to sim time, starting at `start_ns` until /clock says more."""
        if self._override_ns is None:
            self.set_ros_time_override(start_ns)

    def disable_ros_time_override(self) -> None:
        """Switch this ROS clock back to the host's time."""
        previous = self.now_ns()
        with self._changed:
            self._override_ns = None
            self._changed.notify_all()
        for callback in self._jump_callbacks:
            callback(previous, self.now_ns())

    def add_jump_callback(self, callback: JumpCallback) -> None:
        """Call `callback(previous_ns, new_ns)` whenever sim time is set."""
        self._jump_callbacks = (*self._jump_callbacks, callback)

    def remove_jump_callback(self, callback: JumpCallback) -> None:
        """Stop calling `callback`."""
        self._jump_callbacks = tuple(c for c in self._jump_callbacks if c is not callback)

    def sleep_until_ns(self, until_ns: int, stop: threading.Event | None = None) -> bool:
        """Block until the clock reads `until_ns` (sim time included); False if `stop` was set."""
        while True:
            if stop is not None and stop.is_set():
                return False
            now = self.now_ns()
            if now >= until_ns:
                return True
            with self._changed:
                self._sleepers += 1
                try:
                    # Counted first, then looked at again: a tick after this look notifies.
                    now = self.now_ns()
                    if now >= until_ns:
                        return True
                    if self._override_ns is not None:
                        self._changed.wait(0.1)
                    else:
                        self._changed.wait(min((until_ns - now) / _NS, 0.1))
                finally:
                    self._sleepers -= 1

    def sleep_for(self, duration: Duration, stop: threading.Event | None = None) -> bool:
        """Block for `duration` of this clock's time; False if `stop` was set first."""
        return self.sleep_until_ns(self.now_ns() + duration.nanoseconds, stop)
