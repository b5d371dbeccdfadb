"""rclpy's utilities: the default context, `ok`, `shutdown`, ROS argument removal."""

from __future__ import annotations

import sys
import threading
from collections.abc import Sequence

from ar4sim.graph.ros_args import remove_ros_args as _remove_ros_args
from ar4sim.rclpy.context import Context

# rclpy's default context is a process-wide default, replaced after each shutdown.
_default_context: Context | None = None
_default_lock = threading.Lock()


def get_default_context(*, shutting_down: bool = False) -> Context:
    """Return the default context (a fresh one after a shutdown of the previous)."""
    global _default_context
    with _default_lock:
        if _default_context is None:
            _default_context = Context()
        context = _default_context
        if shutting_down:
            _default_context = None
        return context


def remove_ros_args(args: Sequence[str] | None = None) -> list[str]:
    """Return `args` (default `sys.argv`) without the ROS arguments."""
    return _remove_ros_args(list(sys.argv if args is None else args))


def ok(*, context: Context | None = None) -> bool:
    """Return whether `context` (default: the default context) is initialised and open."""
    return (context or get_default_context()).ok()


def shutdown(*, context: Context | None = None) -> None:
    """Shut down `context` (default: the default context, which is then replaced)."""
    (context or get_default_context(shutting_down=True)).shutdown()


def try_shutdown(*, context: Context | None = None) -> None:
    """Shut down `context` unless it already is."""
    global _default_context
    if context is not None:
        context.try_shutdown()
        return
    with _default_lock:
        current = _default_context
    if current is not None:
        current.try_shutdown()
        with _default_lock:
            if _default_context is current and not current.ok():
                _default_context = None


def get_rmw_implementation_identifier() -> str:
    """Return the middleware's name: this graph speaks rmw_zenoh's wire format."""
    return "rmw_zenoh_cpp"


def timeout_sec_to_nsec(timeout_sec: float | None) -> int:
    """Return nanoseconds for a timeout in seconds; -1 (forever) for None or negative."""
    if timeout_sec is None or timeout_sec < 0:
        return -1
    return int(float(timeout_sec) * 1e9)
