"""Timer and Rate (rclpy's) over the graph's: periods of the node clock, sim time included."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.graph.rate import Rate as GraphRate
from ar4sim.graph.timer import Timer as GraphTimer
from ar4sim.rclpy.exceptions import InvalidHandle, ROSInterruptException
from ar4sim.rclpy.impl.callbacks import run_user_callback

if TYPE_CHECKING:
    from ar4sim.graph.callback_groups import CallbackGroup
    from ar4sim.graph.node import Node as GraphNode
    from ar4sim.rclpy.clock import Clock
    from ar4sim.rclpy.context import Context


class Timer(GraphTimer):
    """Calls `callback()` once per `timer_period_ns` of `clock` (a coroutine callback too)."""

    def __init__(
        self, graph_node: GraphNode, period_s: float, callback: Callable[[], Any] | None,
        clock: Clock, callback_group: CallbackGroup, autostart: bool,
    ) -> None:  # fmt: skip
        if period_s < 0:
            raise ValueError(f"timer period must be non-negative, got {period_s}")
        # rclpy allows a zero period (fires on every spin); the graph needs one above zero.
        super().__init__(
            graph_node, max(period_s, 1e-9), self._fire, clock._graph, callback_group, autostart
        )
        self.user_callback = callback
        self._rclpy_clock = clock
        self._last_call_ns = clock._graph.now_ns()
        self._destroyed = False

    def _fire(self) -> None:
        self._last_call_ns = self.clock.now_ns()
        if self.user_callback is not None:
            run_user_callback(self.node, self.user_callback, (), self.callback_group)

    @property
    def handle(self) -> Any:
        """Raise NotImplementedError: there is no rcl timer under this layer."""
        raise NotImplementedError("Timer.handle: there is no rcl timer here")

    @property
    def timer_period_ns(self) -> int:  # type: ignore[override]
        """Return the period in nanoseconds."""
        return self._period_ns

    @timer_period_ns.setter
    def timer_period_ns(self, value: int) -> None:
        self._period_ns = int(value)

    def time_since_last_call(self) -> int:
        """Return nanoseconds since the last call (or since creation)."""
        return self.clock.now_ns() - self._last_call_ns

    def destroy(self) -> None:
        """Cancel the timer and leave its node."""
        self._destroyed = True
        super().destroy()

    def _require_alive(self) -> None:
        if self._destroyed:
            raise InvalidHandle("cannot use Destroyable because destruction was requested")


class Rate:
    """Sleep so that a loop runs at `frequency` Hz of a clock; wakes at context shutdown."""

    def __init__(self, frequency: float, clock: Clock, context: Context) -> None:
        if frequency <= 0:
            raise ValueError(f"frequency must be > 0, got {frequency}")
        self._context = context
        self._rate = GraphRate(frequency, clock._graph, context._shutdown_event)
        self._destroyed = False

    def sleep(self) -> None:
        """Sleep until the next period; ROSInterruptException when the context shut down."""
        if self._destroyed:
            raise RuntimeError("Rate was destroyed")
        if not self._context.ok() or not self._rate.sleep():
            raise ROSInterruptException()

    def destroy(self) -> None:
        """Release the rate."""
        self._destroyed = True
