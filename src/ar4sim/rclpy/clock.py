"""Clocks (rclpy's `Clock`, `ROSClock`, jump thresholds) over the graph's clock.

An rclpy clock is a view of one `ar4sim.graph.clock.Clock`: a node's `get_clock()` is a ROSClock
over the graph node's own clock, so it follows `/clock` under `use_sim_time` as the node does.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import IntEnum
from typing import TYPE_CHECKING, Any

from ar4sim.graph.clock import Clock as GraphClock
from ar4sim.rclpy.clock_type import ClockType
from ar4sim.rclpy.duration import Duration
from ar4sim.rclpy.time import Time

if TYPE_CHECKING:
    from ar4sim.rclpy.context import Context

__all__ = [
    "Clock",
    "ClockChange",
    "ClockType",
    "JumpHandle",
    "JumpThreshold",
    "ROSClock",
    "TimeJump",
]


class ClockChange(IntEnum):
    """What a time jump changed (values as rcl's)."""

    ROS_TIME_NO_CHANGE = 1
    ROS_TIME_ACTIVATED = 2
    ROS_TIME_DEACTIVATED = 3
    SYSTEM_TIME_NO_CHANGE = 4


class JumpThreshold:
    """When a jump callback fires: a forward jump, a backward jump, or a clock change."""

    def __init__(
        self,
        *,
        min_forward: Duration | None,
        min_backward: Duration | None,
        on_clock_change: bool = True,
    ) -> None:
        if min_forward is not None and min_forward.nanoseconds <= 0:
            raise ValueError("min_forward must be a positive non-zero duration")
        if min_backward is not None and min_backward.nanoseconds >= 0:
            raise ValueError("min_backward must be a negative non-zero duration")
        if min_forward is None and min_backward is None and not on_clock_change:
            raise ValueError("At least one jump threshold must be enabled")
        self.min_forward = min_forward
        self.min_backward = min_backward
        self.on_clock_change = on_clock_change


class TimeJump:
    """A jump of a clock: what changed and by how much."""

    def __init__(self, clock_change: ClockChange, delta: Duration) -> None:
        if not isinstance(clock_change, ClockChange):
            raise TypeError("clock_change must be an instance of rclpy.clock.ClockChange")
        self._clock_change = clock_change
        self._delta = delta

    @property
    def clock_change(self) -> ClockChange:
        """Return what changed."""
        return self._clock_change

    @property
    def delta(self) -> Duration:
        """Return the jump."""
        return self._delta


class JumpHandle:
    """A jump callback registered on a clock; `unregister` removes it.

    The graph tells a clock's jumps after the fact, so `pre_callback` runs just before
    `post_callback`, both after the new time is set.
    """

    def __init__(
        self,
        *,
        clock: Clock,
        threshold: JumpThreshold,
        pre_callback: Callable[[], None] | None,
        post_callback: Callable[[TimeJump], None] | None,
    ) -> None:
        if pre_callback is None and post_callback is None:
            raise ValueError("One of pre_callback or post_callback must be callable")
        if pre_callback is not None and not callable(pre_callback):
            raise ValueError("pre_callback must be callable if given")
        if post_callback is not None and not callable(post_callback):
            raise ValueError("post_callback must be callable if given")
        self._clock: Clock | None = clock
        self._threshold = threshold
        self._pre = pre_callback
        self._post = post_callback
        self._active = clock._graph.ros_time_is_active
        clock._graph.add_jump_callback(self._on_jump)

    def _on_jump(self, previous_ns: int, new_ns: int) -> None:
        assert self._clock is not None
        active = self._clock._graph.ros_time_is_active
        was_active, self._active = self._active, active
        delta = Duration(nanoseconds=new_ns - previous_ns)
        if active != was_active:
            if not self._threshold.on_clock_change:
                return
            change = ClockChange.ROS_TIME_ACTIVATED if active else ClockChange.ROS_TIME_DEACTIVATED
        else:
            forward, backward = self._threshold.min_forward, self._threshold.min_backward
            exceeded = (forward is not None and delta >= forward) or (
                backward is not None and delta <= backward
            )
            if not exceeded:
                return
            change = ClockChange.ROS_TIME_NO_CHANGE
        if self._pre is not None:
            self._pre()
        if self._post is not None:
            self._post(TimeJump(change, delta))

    def unregister(self) -> None:
        """Remove the callback from its clock."""
        if self._clock is not None:
            self._clock._graph.remove_jump_callback(self._on_jump)
            self._clock = None


class Clock:
    """A clock of one type (SYSTEM_TIME, STEADY_TIME or ROS_TIME)."""

    def __init__(self, *, clock_type: ClockType = ClockType.SYSTEM_TIME) -> None:
        if not isinstance(clock_type, ClockType):
            raise TypeError("Clock type must be a ClockType enum")
        self._graph = GraphClock(clock_type)

    @classmethod
    def _over(cls, graph_clock: GraphClock) -> Clock:
        """Return a clock of this class that views `graph_clock` (a node's clock)."""
        clock = cls.__new__(cls)
        clock._graph = graph_clock
        return clock

    def __new__(cls, *args: Any, **kwargs: Any) -> Clock:
        """Return a ROSClock for `Clock(clock_type=ROS_TIME)`, as rclpy does."""
        # rclpy hands back a ROSClock for Clock(clock_type=ROS_TIME).
        if cls is Clock and kwargs.get("clock_type") == ClockType.ROS_TIME:
            return super().__new__(ROSClock)
        return super().__new__(cls)

    @property
    def clock_type(self) -> ClockType:
        """Return the clock's type."""
        return self._graph.clock_type

    @property
    def handle(self) -> Any:
        """Raise NotImplementedError: there is no rcl clock under this layer."""
        raise NotImplementedError("Clock.handle: there is no rcl clock here")

    def __repr__(self) -> str:
        return f"Clock(clock_type={self.clock_type.name})"

    def now(self) -> Time:
        """Return the current time of this clock."""
        return Time(nanoseconds=self._graph.now_ns(), clock_type=self.clock_type)

    def create_jump_callback(
        self,
        threshold: JumpThreshold,
        *,
        pre_callback: Callable[[], None] | None = None,
        post_callback: Callable[[TimeJump], None] | None = None,
    ) -> JumpHandle:
        """Call `post_callback(TimeJump)` when the clock jumps past `threshold`."""
        return JumpHandle(
            clock=self, threshold=threshold, pre_callback=pre_callback, post_callback=post_callback
        )

    def sleep_until(self, until: Time, context: Context | None = None) -> bool:
        """Sleep until this clock reads `until`; False when the context shut down first."""
        from ar4sim.rclpy.exceptions import NotInitializedException
        from ar4sim.rclpy.utilities import get_default_context

        if context is None:
            context = get_default_context()
        if not context.ok():
            raise NotInitializedException()
        if until.clock_type != self.clock_type:
            raise ValueError("until's clock type does not match this clock's type")
        return self._graph.sleep_until_ns(until.nanoseconds, context._shutdown_event)

    def sleep_for(self, rel_time: Duration, context: Context | None = None) -> bool:
        """Sleep for `rel_time` of this clock; False when the context shut down first."""
        return self.sleep_until(self.now() + rel_time, context)


class ROSClock(Clock):
    """A ROS_TIME clock: the host's time, or `/clock` while ROS time is active."""

    def __init__(self) -> None:
        super().__init__(clock_type=ClockType.ROS_TIME)

    @property
    def ros_time_is_active(self) -> bool:
        """Return whether the clock follows an override (sim time)."""
        return self._graph.ros_time_is_active

    def _set_ros_time_is_active(self, enabled: bool) -> None:
        if enabled:
            self._graph.enable_ros_time_override(0)
        else:
            self._graph.disable_ros_time_override()

    def set_ros_time_override(self, time: Time) -> None:
        """Make the clock read `time` while ROS time is active."""
        if not isinstance(time, Time):
            raise TypeError("Time must be specified as rclpy.time.Time")
        self._graph.set_ros_time_override(time.nanoseconds)
