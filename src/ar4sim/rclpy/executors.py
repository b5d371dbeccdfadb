"""Executors (rclpy's) over the graph's executors.

The graph's executor does the waiting and the dispatch; this layer adds rclpy's semantics: a
Context whose shutdown wakes and stops spinning (`ExternalShutdownException`), exceptions of
callbacks raised from `spin_once` instead of logged, coroutine callbacks run as Tasks, and
`timeout_sec` where the graph says `timeout_s`.
"""

from __future__ import annotations

import collections
import os
import threading
import time
import warnings
from collections.abc import Callable
from types import CoroutineType
from typing import TYPE_CHECKING, Any

from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.executors import Executor as GraphExecutor
from ar4sim.graph.executors import MultiThreadedExecutor as GraphMultiThreadedExecutor
from ar4sim.graph.executors import Waitable
from ar4sim.graph.future import Future as GraphFuture
from ar4sim.rclpy.task import Task

if TYPE_CHECKING:
    from ar4sim.graph.node import Node as GraphNode
    from ar4sim.rclpy.context import Context
    from ar4sim.rclpy.node import Node

__all__ = [
    "ConditionReachedException",
    "Executor",
    "ExternalShutdownException",
    "MultiThreadedExecutor",
    "ShutdownException",
    "SingleThreadedExecutor",
    "TimeoutException",
]


class TimeoutException(Exception):
    """A wait timed out."""


class ShutdownException(Exception):
    """The executor was shut down."""


class ExternalShutdownException(Exception):
    """The context was shut down (by `rclpy.shutdown()`, SIGTERM or Ctrl-C elsewhere)."""


class ConditionReachedException(Exception):
    """The future waited on is complete."""


def _timeout_s(timeout_sec: float | None) -> float | None:
    """Return rclpy's timeout as the graph's: None or negative waits forever."""
    return None if timeout_sec is None or timeout_sec < 0 else float(timeout_sec)


class Executor(GraphExecutor):
    """Base of rclpy's executors: nodes, tasks, and the rclpy rules for ending a spin."""

    def __init__(self, *, context: Context | None = None) -> None:
        from ar4sim.rclpy.utilities import get_default_context

        super().__init__()
        self._context = context or get_default_context()
        self._rclpy_nodes: dict[int, Node] = {}
        self._errors: collections.deque[BaseException] = collections.deque()
        self._ran = threading.Event()
        self._context.on_shutdown(self.wake)

    @property
    def context(self) -> Context:
        """Return the context whose shutdown ends spinning."""
        return self._context

    # -- nodes ---------------------------------------------------------------------------------

    def add_node(self, node: Any) -> bool:
        """Run the callbacks of `node` here; return False if it already was."""
        graph_node = node._graph_node()
        added = super().add_node(graph_node)
        if added:
            self._rclpy_nodes[id(graph_node)] = node
        return added

    def remove_node(self, node: Any) -> None:
        """Stop running the callbacks of `node` (an rclpy node, or its graph node)."""
        graph_node: GraphNode = node._node if hasattr(node, "_node") else node
        self._rclpy_nodes.pop(id(graph_node), None)
        super().remove_node(graph_node)

    def get_nodes(self) -> list[Any]:
        """Return the nodes added to this executor."""
        return [self._rclpy_nodes.get(id(n), n) for n in super().get_nodes()]

    # -- tasks and callbacks -------------------------------------------------------------------

    def create_task(self, callback: Callable[..., Any] | Any, *args: Any, **kwargs: Any) -> Task:
        """Return a Task running `callback(*args, **kwargs)` (a coroutine too) in this executor."""
        task = Task(callback, args, kwargs, executor=self)
        self._notify(task)
        return task

    def _step(self, task: Task) -> None:
        """Run one step of `task`; keep its exception for `spin_once` to raise."""
        task()
        error = task.exception()
        if task.done() and error is not None:
            self._errors.append(error)

    def _run_callback(
        self, callback: Callable[..., Any], args: tuple[Any, ...], group: CallbackGroup,
        on_done: Callable[[Any], Any] | None = None,
        on_error: Callable[[BaseException], Any] | None = None,
    ) -> None:  # fmt: skip
        """Run a user callback; a coroutine it returns goes on as a Task of `group`.

        `on_done(result)` gets the callback's result (the coroutine's when it finishes);
        `on_error(exc)` its exception, which `spin_once` raises too, as rclpy's does.
        """
        try:
            result = callback(*args)
        except Exception as exc:
            if on_error is not None:
                on_error(exc)
            self._errors.append(exc)
            return
        if not isinstance(result, CoroutineType):
            if on_done is not None:
                on_done(result)
            return
        task = Task(result, executor=self)
        task.callback_group = group

        def finished(done: Any) -> None:
            error = done.exception()
            if error is None and on_done is not None:
                on_done(done.result())
            elif error is not None and on_error is not None:
                on_error(error)

        task.add_done_callback(finished)
        self._step(task)

    def _raise_error(self) -> None:
        if self._errors:
            raise self._errors.popleft()

    def _check_context(self) -> None:
        if not self._context.ok():
            raise ExternalShutdownException()

    # -- spinning ------------------------------------------------------------------------------

    def spin(self) -> None:
        """Run callbacks until the executor or its context is shut down."""
        while self._context.ok() and not self.is_shutdown:
            self.spin_once()

    def spin_once(self, timeout_sec: float | None = None) -> None:
        """Wait up to `timeout_sec` (None or negative: forever; 0: not at all), run one callback."""
        # In line rather than through _check_context and _timeout_s: a spin_once per message.
        context = self._context
        if not context.ok():
            raise ExternalShutdownException()
        super().spin_once(None if timeout_sec is None or timeout_sec < 0 else float(timeout_sec))
        if not context.ok() and not self.is_shutdown:
            raise ExternalShutdownException()
        if self._errors:
            raise self._errors.popleft()

    def spin_once_until_future_complete(
        self, future: GraphFuture[Any], timeout_sec: float | None = None
    ) -> None:
        """Run one callback, or return when `future` completes or `timeout_sec` passed."""
        future.add_done_callback(lambda _f: self.wake())
        if not future.done():
            self.spin_once(timeout_sec)

    def spin_until_future_complete(  # type: ignore[override]
        self, future: GraphFuture[Any], timeout_sec: float | None = None
    ) -> None:
        """Run callbacks until `future` is done, `timeout_sec` passed, or shutdown."""
        future.add_done_callback(lambda _f: self.wake())
        timeout_s = _timeout_s(timeout_sec)
        end = None if timeout_s is None else time.monotonic() + timeout_s
        while self._context.ok() and not future.done() and not self.is_shutdown:
            remaining = None if end is None else end - time.monotonic()
            if remaining is not None and remaining <= 0:
                return
            self.spin_once_until_future_complete(future, remaining)

    def shutdown(self, timeout_sec: float | None = None) -> bool:
        """Stop spinning and detach the nodes; return True."""
        return super().shutdown(_timeout_s(timeout_sec))

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.shutdown()


class SingleThreadedExecutor(Executor):
    """Runs every callback in the thread that spins."""


class MultiThreadedExecutor(Executor, GraphMultiThreadedExecutor):  # type: ignore[misc]
    """Runs callbacks in `num_threads` worker threads while a spin call is active.

    Callback groups say what may overlap; a callback still running when `spin_once` returns
    finishes in its worker.
    """

    def __init__(self, num_threads: int | None = None, *, context: Context | None = None) -> None:
        Executor.__init__(self, context=context)
        if num_threads is None:
            num_threads = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else 2
        if num_threads == 1:
            warnings.warn(
                "MultiThreadedExecutor is used with a single thread.\n"
                "Use the SingleThreadedExecutor instead.",
                stacklevel=2,
            )
        self.num_threads = num_threads
        self._spinning = threading.Event()
        self._spin_calls = 0
        self._spin_lock = threading.Lock()
        self._workers: list[threading.Thread] = []

    def _work(self) -> None:
        while not self.is_shutdown:
            if not self._spinning.wait(0.25):
                continue
            GraphExecutor.spin_once(self, 0.1)

    def _start_spinning(self) -> None:
        with self._spin_lock:
            self._spin_calls += 1
            self._spinning.set()
            if not self._workers:
                self._workers = [
                    threading.Thread(target=self._work, daemon=True, name=f"rclpy-executor-{i}")
                    for i in range(self.num_threads)
                ]
                for worker in self._workers:
                    worker.start()

    def _stop_spinning(self) -> None:
        with self._spin_lock:
            self._spin_calls -= 1
            if self._spin_calls == 0:
                self._spinning.clear()

    def _execute(self, entity: Waitable) -> bool:
        ran = super()._execute(entity)
        if ran:
            self._ran.set()  # what spin_once and spin wait for
        return ran

    def spin_once(self, timeout_sec: float | None = None) -> None:
        """Let the workers run until one callback ran or `timeout_sec` passed."""
        self._check_context()
        self._ran.clear()
        self._start_spinning()
        try:
            timeout_s = _timeout_s(timeout_sec)
            end = None if timeout_s is None else time.monotonic() + timeout_s
            while not self._ran.is_set() and self._context.ok() and not self.is_shutdown:
                remaining = 0.25 if end is None else min(0.25, end - time.monotonic())
                if remaining <= 0:
                    break
                self._ran.wait(remaining)
        finally:
            self._stop_spinning()
        self._raise_error()

    def spin(self) -> None:
        """Run callbacks in the workers until the executor or its context is shut down."""
        self._start_spinning()
        try:
            while self._context.ok() and not self.is_shutdown:
                self._ran.wait(0.25)
                self._ran.clear()
                self._raise_error()
        finally:
            self._stop_spinning()

    def spin_once_until_future_complete(
        self, future: GraphFuture[Any], timeout_sec: float | None = None
    ) -> None:
        """Let the workers run until `future` completes or `timeout_sec` passed."""
        done = threading.Event()
        future.add_done_callback(lambda _f: done.set())
        self._start_spinning()
        try:
            timeout_s = _timeout_s(timeout_sec)
            end = None if timeout_s is None else time.monotonic() + timeout_s
            while not done.is_set() and self._context.ok() and not self.is_shutdown:
                remaining = 0.25 if end is None else min(0.25, end - time.monotonic())
                if remaining <= 0:
                    break
                done.wait(remaining)
        finally:
            self._stop_spinning()
        self._raise_error()

    def shutdown(self, timeout_sec: float | None = None) -> bool:
        """Stop the workers (waiting up to `timeout_sec` for running callbacks)."""
        Executor.shutdown(self, timeout_sec)
        for worker in self._workers:
            if worker is not threading.current_thread():
                worker.join(_timeout_s(timeout_sec))
        return True
