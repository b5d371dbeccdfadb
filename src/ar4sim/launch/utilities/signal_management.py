"""Handle POSIX signals inside an asyncio loop, without taking them from anyone else.

A manager is given the write end of a socket pair as the interpreter's signal wakeup fd; the
interpreter writes each signal number there, the loop reads the other end and calls the
handler registered for it. Whatever wakeup fd was set before is kept and fed the same bytes,
so handlers installed with `signal.signal` (and asyncio's own) keep working.
"""

from __future__ import annotations

import asyncio
import os
import signal
import socket
import threading
from collections.abc import Callable
from types import TracebackType
from typing import ClassVar

SignalHandler = Callable[[int], None]


class AsyncSafeSignalManager:
    """A context manager that, while entered, calls registered handlers from `loop`.

    Handlers may be registered (or removed) at any time; they run only while the manager is
    entered, and they run in the loop, so they may touch it freely. A manager may be entered
    again after it exits, and managers may nest: each keeps its own handlers, and the inner one
    forwards every signal to the outer one. Entering outside the main thread raises ValueError,
    as `signal.set_wakeup_fd` does.

    While the outermost manager is entered, `signal.set_wakeup_fd` is replaced so that code run
    inside (an event loop being created, say) sets the fd at the far end of the chain instead
    of cutting the managers off.
    """

    _innermost: ClassVar[AsyncSafeSignalManager | None] = None
    _set_wakeup_fd: ClassVar[Callable[..., int]] = staticmethod(signal.set_wakeup_fd)

    def __init__(self, loop: asyncio.AbstractEventLoop) -> None:
        self._loop = loop
        self._handlers: dict[int, SignalHandler] = {}
        self._outer: AsyncSafeSignalManager | None = None
        self._forward_fd = -1  # the wakeup fd that was set before this manager's own
        self._reader: socket.socket | None = None
        self._writer: socket.socket | None = None

    def __enter__(self) -> AsyncSafeSignalManager:
        reader, writer = socket.socketpair()
        reader.setblocking(False)
        writer.setblocking(False)
        self._loop.add_reader(reader.fileno(), self._drain)
        try:
            self._forward_fd = AsyncSafeSignalManager._set_wakeup_fd(writer.fileno())
        except BaseException:
            self._loop.remove_reader(reader.fileno())
            reader.close()
            writer.close()
            raise
        self._reader, self._writer = reader, writer
        self._outer = AsyncSafeSignalManager._innermost
        AsyncSafeSignalManager._innermost = self
        if self._outer is None:
            signal.set_wakeup_fd = self._set_far_end  # type: ignore[assignment]
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        reader, writer = self._reader, self._writer
        assert reader is not None and writer is not None, "exit without enter"
        try:
            AsyncSafeSignalManager._set_wakeup_fd(self._forward_fd)
        finally:
            self._forward_fd = -1
            self._loop.remove_reader(reader.fileno())
            if self._outer is None:
                signal.set_wakeup_fd = AsyncSafeSignalManager._set_wakeup_fd
            AsyncSafeSignalManager._innermost = self._outer
            self._outer = None
            reader.close()
            writer.close()
            self._reader = self._writer = None

    def _set_far_end(self, fd: int, *, warn_on_full_buffer: bool = True) -> int:
        """Stand in for `signal.set_wakeup_fd` while entered: replace the fd the chain feeds."""
        if threading.current_thread() is not threading.main_thread():
            raise ValueError("set_wakeup_fd only works in main thread of the main interpreter")
        previous, self._forward_fd = self._forward_fd, fd
        return previous

    def _drain(self) -> None:
        """Read the signal numbers written so far, handle each, and pass them on."""
        assert self._reader is not None
        while True:
            try:
                data = self._reader.recv(4096)
            except InterruptedError:
                continue
            except BlockingIOError:
                return
            if not data:
                return
            for signum in data:
                handler = self._handlers.get(signum)
                if handler is not None:
                    handler(signum)
            if self._forward_fd != -1:
                try:
                    os.write(self._forward_fd, data)
                except BlockingIOError:
                    pass  # the next one in the chain is full: it has signals to read already

    def handle(
        self, signum: signal.Signals | int, handler: SignalHandler | None
    ) -> SignalHandler | None:
        """Register `handler` (called with the signal number) for `signum`, or remove it (None).

        Returns the handler registered before, if any. Raises ValueError for an unknown signal
        number or a handler that is not callable.
        """
        number = signal.Signals(signum)
        if handler is None:
            return self._handlers.pop(number, None)
        if not callable(handler):
            raise ValueError(f"signal handler must be a callable or None, got {handler!r}")
        previous = self._handlers.get(number)
        self._handlers[number] = handler
        return previous
