"""Time: a point in time of one clock type, in integer nanoseconds (rclpy's `Time`)."""

from __future__ import annotations

from typing import Any

from ar4sim.graph.clock import ClockType
from ar4sim.graph.clock import Time as GraphTime
from ar4sim.rclpy.duration import S_TO_NS, Duration


class Time:
    """A point in time; only comparable with times of the same clock type."""

    def __init__(
        self,
        *,
        seconds: float = 0,
        nanoseconds: int = 0,
        clock_type: ClockType = ClockType.SYSTEM_TIME,
    ) -> None:
        if not isinstance(clock_type, ClockType):
            raise TypeError("Clock type must be a ClockType enum")
        if seconds < 0:
            raise ValueError("Seconds value must not be negative")
        if nanoseconds < 0:
            raise ValueError("Nanoseconds value must not be negative")
        total = int(seconds * S_TO_NS) + int(nanoseconds)
        if total >= 2**63:
            raise OverflowError("Total nanoseconds value is too large to store in C time point.")
        self._nanoseconds = total
        self._clock_type = clock_type

    @classmethod
    def _from_graph(cls, time: GraphTime) -> Time:
        return cls(nanoseconds=time.nanoseconds, clock_type=time.clock_type)

    @property
    def nanoseconds(self) -> int:
        """Return nanoseconds since the clock's epoch."""
        return self._nanoseconds

    def seconds_nanoseconds(self) -> tuple[int, int]:
        """Return (whole seconds, nanoseconds within the second)."""
        sec, nsec = divmod(self._nanoseconds, S_TO_NS)
        return sec, nsec

    @property
    def clock_type(self) -> ClockType:
        """Return the clock type of this time."""
        return self._clock_type

    def __repr__(self) -> str:
        return f"Time(nanoseconds={self._nanoseconds}, clock_type={self._clock_type.name})"

    def __hash__(self) -> int:
        return hash((self._nanoseconds, self._clock_type))

    def __add__(self, other: Duration) -> Time:
        if isinstance(other, Duration):
            total = self._nanoseconds + other.nanoseconds
            if total >= 2**63:
                raise OverflowError("Addition leads to overflow in C storage.")
            if total < 0:
                raise ValueError("Addition leads to negative time.")
            return Time(nanoseconds=total, clock_type=self._clock_type)
        return NotImplemented

    def __radd__(self, other: Duration) -> Time:
        return self.__add__(other)

    def __sub__(self, other: Time | Duration) -> Any:
        if isinstance(other, Time):
            if other._clock_type != self._clock_type:
                raise TypeError("Can't subtract times with different clock types")
            return Duration(nanoseconds=self._nanoseconds - other._nanoseconds)
        if isinstance(other, Duration):
            total = self._nanoseconds - other.nanoseconds
            if total < 0:
                raise ValueError("Subtraction leads to negative time.")
            return Time(nanoseconds=total, clock_type=self._clock_type)
        return NotImplemented

    def _compare(self, other: object) -> int | None:
        if not isinstance(other, Time):
            return None
        if other._clock_type != self._clock_type:
            raise TypeError("Can't compare times with different clock types")
        return (self._nanoseconds > other._nanoseconds) - (self._nanoseconds < other._nanoseconds)

    def __eq__(self, other: object) -> bool:
        order = self._compare(other)
        return NotImplemented if order is None else order == 0

    def __lt__(self, other: object) -> bool:
        order = self._compare(other)
        return NotImplemented if order is None else order < 0

    def __le__(self, other: object) -> bool:
        order = self._compare(other)
        return NotImplemented if order is None else order <= 0

    def __gt__(self, other: object) -> bool:
        order = self._compare(other)
        return NotImplemented if order is None else order > 0

    def __ge__(self, other: object) -> bool:
        order = self._compare(other)
        return NotImplemented if order is None else order >= 0

    def to_msg(self) -> Any:
        """Return the time as a builtin_interfaces/msg/Time message."""
        from ar4sim.rclpy.impl.convert import interface_class

        sec, nanosec = self.seconds_nanoseconds()
        return interface_class("builtin_interfaces/msg/Time")(sec=sec, nanosec=nanosec)

    @classmethod
    def from_msg(cls, msg: Any, clock_type: ClockType = ClockType.ROS_TIME) -> Time:
        """Return the time a builtin_interfaces/msg/Time message holds."""
        from ar4sim.rclpy.impl.convert import interface_class

        if not isinstance(msg, interface_class("builtin_interfaces/msg/Time")):
            raise TypeError("Must pass a builtin_interfaces.msg.Time object")
        return cls(seconds=msg.sec, nanoseconds=msg.nanosec, clock_type=clock_type)
