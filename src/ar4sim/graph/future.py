"""A Future completed from any thread, as rclpy's: result, exception, done callbacks."""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from typing import Any, Generic, TypeVar

T = TypeVar("T")
_log = logging.getLogger("ar4sim.graph.future")


class Future(Generic[T]):
    """The outcome of an asynchronous operation (a service call, a goal, a result)."""

    def __init__(self) -> None:
        self._done = threading.Event()
        self._lock = threading.Lock()
        self._result: T | None = None
        self._exception: BaseException | None = None
        self._cancelled = False
        self._callbacks: list[Callable[[Future[T]], Any]] = []

    def done(self) -> bool:
        """Return whether a result, an exception or a cancellation is set."""
        return self._done.is_set()

    def cancelled(self) -> bool:
        """Return whether the future was cancelled."""
        return self._cancelled

    def cancel(self) -> bool:
        """Cancel the future unless it is done; return whether it is now cancelled."""
        return self._finish(None, None, cancelled=True)

    def set_result(self, result: T) -> None:
        """Complete the future with `result` (ignored when already done)."""
        self._finish(result, None)

    def set_exception(self, exception: BaseException) -> None:
        """Complete the future with `exception` (ignored when already done)."""
        self._finish(None, exception)

    def _finish(
        self, result: T | None, exception: BaseException | None, cancelled: bool = False
    ) -> bool:
        with self._lock:
            if self._done.is_set():
                return self._cancelled and cancelled
            self._result, self._exception, self._cancelled = result, exception, cancelled
            self._done.set()
            callbacks, self._callbacks = self._callbacks, []
        for callback in callbacks:
            self._run_callback(callback)
        return True

    def _run_callback(self, callback: Callable[[Future[T]], Any]) -> None:
        try:
            callback(self)
        except Exception:  # a done callback must not break whoever completed the future
            _log.exception("a done callback of a Future raised")

    def add_done_callback(self, callback: Callable[[Future[T]], Any]) -> None:
        """Call `callback(future)` once done (at once, in this thread, when already done)."""
        with self._lock:
            if not self._done.is_set():
                self._callbacks.append(callback)
                return
        self._run_callback(callback)

    def wait(self, timeout_s: float | None = None) -> bool:
        """Block until done or `timeout_s` passed; return whether done."""
        return self._done.wait(timeout_s)

    def result(self) -> T | None:
        """Return the result (None while not done); raise the exception the future holds."""
        if self._exception is not None:
            raise self._exception
        return self._result

    def exception(self) -> BaseException | None:
        """Return the exception the future holds, if any."""
        return self._exception
