"""Future and Task (rclpy's): a Future is the graph's, awaitable; a Task runs a coroutine.

A Task is run by an executor one step at a time: a step runs the coroutine until it awaits a
Future, and the Future's completion puts the Task back on the executor's ready queue.
"""

from __future__ import annotations

import inspect
import threading
from collections.abc import Callable, Generator
from typing import TYPE_CHECKING, Any, TypeVar

from ar4sim.graph.callback_groups import CallbackGroup, ReentrantCallbackGroup
from ar4sim.graph.future import Future as GraphFuture

if TYPE_CHECKING:
    from ar4sim.rclpy.executors import Executor

T = TypeVar("T")


class Future(GraphFuture[T]):
    """The outcome of an asynchronous operation; `await future` inside a coroutine callback."""

    def __init__(self, *, executor: Executor | None = None) -> None:
        super().__init__()
        self._executor = executor

    def __await__(self) -> Generator[Any, None, T | None]:
        while not self.done():
            yield self  # the Task stepping this coroutine resumes it when this completes
        return self.result()

    def remove_done_callback(self, callback: Callable[[Future[T]], Any]) -> bool:
        """Remove a done callback; return whether it was there."""
        with self._lock:
            if callback in self._callbacks:
                self._callbacks.remove(callback)
                return True
        return False


class Task(Future[Any]):
    """A callable (a coroutine or a plain function) run by an executor, with its result."""

    def __init__(
        self,
        handler: Callable[..., Any] | Any,
        args: tuple[Any, ...] | list[Any] | None = None,
        kwargs: dict[str, Any] | None = None,
        executor: Executor | None = None,
    ) -> None:
        super().__init__(executor=executor)
        self._args = tuple(args or ())
        self._kwargs = dict(kwargs or {})
        self._handler: Any = handler
        if inspect.iscoroutinefunction(handler):
            self._handler = handler(*self._args, **self._kwargs)
        self._step_lock = threading.Lock()
        self._executing = False
        self.callback_group: CallbackGroup = ReentrantCallbackGroup()
        self._runnable = True

    def executing(self) -> bool:
        """Return whether a step of the task is running now."""
        return self._executing

    def __call__(self) -> None:
        """Run one step: the whole function, or the coroutine up to its next await."""
        if self.done() or not self._step_lock.acquire(blocking=False):
            return
        self._executing = True
        self._runnable = False
        try:
            if inspect.iscoroutine(self._handler):
                try:
                    awaited = self._handler.send(None)
                except StopIteration as stop:
                    self.set_result(stop.value)
                except Exception as exc:
                    self.set_exception(exc)
                else:
                    self._resume_after(awaited)
            else:
                try:
                    self.set_result(self._handler(*self._args, **self._kwargs))
                except Exception as exc:
                    self.set_exception(exc)
        finally:
            self._executing = False
            self._step_lock.release()

    def _resume_after(self, awaited: Any) -> None:
        if isinstance(awaited, GraphFuture) and not awaited.done():
            awaited.add_done_callback(lambda _f: self._wake())
        else:
            self._wake()

    def _wake(self) -> None:
        self._runnable = True
        if self._executor is not None:
            self._executor._notify(self)

    def cancel(self) -> bool:
        """Cancel the task unless it is done or running; close its coroutine."""
        if self._executing or self.done():
            return False
        if inspect.iscoroutine(self._handler):
            self._handler.close()
        return super().cancel()

    # -- what the graph executor runs ------------------------------------------------------------

    def _take(self) -> Callable[[], Any] | None:
        if self.done() or not self._runnable:
            return None
        executor = self._executor
        return (lambda: executor._step(self)) if executor is not None else self

    def _pending(self) -> int:
        return 0 if self.done() or not self._runnable else 1
