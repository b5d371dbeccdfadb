"""Chaining a graph Future into an rclpy Future whose result is converted (store -> rosidl)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ar4sim.graph.future import Future as GraphFuture
from ar4sim.rclpy.task import Future


def chain(source: GraphFuture[Any], convert: Callable[[Any], Any]) -> Future[Any]:
    """Return a Future completed with `convert(result)` (or the exception) of `source`."""
    target: Future[Any] = Future()

    def done(finished: GraphFuture[Any]) -> None:
        error = finished.exception()
        if error is not None:
            target.set_exception(error)
            return
        try:
            target.set_result(convert(finished.result()))
        except Exception as exc:
            target.set_exception(exc)

    source.add_done_callback(done)
    return target


def drive(coroutine: Any) -> Any:
    """Run `coroutine` to its end in this thread, blocking on each Future it awaits."""
    while True:
        try:
            awaited = coroutine.send(None)
        except StopIteration as stop:
            return stop.value
        if isinstance(awaited, GraphFuture):
            awaited.wait()
