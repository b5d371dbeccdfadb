"""Duration: a signed span of time in integer nanoseconds (rclpy's `Duration`)."""

from __future__ import annotations

from typing import Any

S_TO_NS = 1_000_000_000


class Duration:
    """A span of time; keyword construction from `seconds` and `nanoseconds`, summed."""

    def __init__(self, *, seconds: float = 0, nanoseconds: int = 0) -> None:
        total = int(seconds * S_TO_NS) + int(nanoseconds)
        if total >= 2**63 or total < -(2**63):
            raise OverflowError("Total nanoseconds value is too large to store in C duration.")
        self._nanoseconds = total

    @property
    def nanoseconds(self) -> int:
        """Return the duration in nanoseconds."""
        return self._nanoseconds

    def __repr__(self) -> str:
        return f"Duration(nanoseconds={self._nanoseconds})"

    def __str__(self) -> str:
        if self._nanoseconds == Infinite._nanoseconds:
            return "Infinite"
        return f"{self._nanoseconds} nanoseconds"

    def __hash__(self) -> int:
        return hash(self._nanoseconds)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Duration):
            return self._nanoseconds == other._nanoseconds
        return NotImplemented

    def __lt__(self, other: object) -> bool:
        if isinstance(other, Duration):
            return self._nanoseconds < other._nanoseconds
        return NotImplemented

    def __le__(self, other: object) -> bool:
        if isinstance(other, Duration):
            return self._nanoseconds <= other._nanoseconds
        return NotImplemented

    def __gt__(self, other: object) -> bool:
        if isinstance(other, Duration):
            return self._nanoseconds > other._nanoseconds
        return NotImplemented

    def __ge__(self, other: object) -> bool:
        if isinstance(other, Duration):
            return self._nanoseconds >= other._nanoseconds
        return NotImplemented

    def to_msg(self) -> Any:
        """Return the duration as a builtin_interfaces/msg/Duration message."""
        from ar4sim.rclpy.impl.convert import interface_class

        sec, nanosec = divmod(self._nanoseconds, S_TO_NS)
        return interface_class("builtin_interfaces/msg/Duration")(sec=sec, nanosec=nanosec)

    @classmethod
    def from_msg(cls, msg: Any) -> Duration:
        """Return the duration a builtin_interfaces/msg/Duration message holds."""
        from ar4sim.rclpy.impl.convert import interface_class

        if not isinstance(msg, interface_class("builtin_interfaces/msg/Duration")):
            raise TypeError("Must pass a builtin_interfaces.msg.Duration object")
        return cls(seconds=msg.sec, nanoseconds=msg.nanosec)

    def get_c_duration(self) -> Any:
        """Raise NotImplementedError: there is no C duration under this layer."""
        raise NotImplementedError("Duration.get_c_duration: there is no rcl duration here")


Infinite = Duration(nanoseconds=2**63 - 1)
"""The longest duration (rmw's infinite), as rclpy names it."""
