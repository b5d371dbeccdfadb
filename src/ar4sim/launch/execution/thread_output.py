"""Route what an embedded node's thread prints to that node's `[name-N]` output.

While a launch runs, `sys.stdout` and `sys.stderr` are replaced by a router. A write from a
thread that an embedded node registered goes to that node's line handler; any other thread's
write goes to the original stream unchanged.
"""

from __future__ import annotations

import io
import threading
from collections.abc import Callable
from typing import TextIO

LineHandler = Callable[[str], None]


class ThreadRoutedStream(io.TextIOBase):
    """A text stream that splits writes into lines per thread and hands them to handlers."""

    def __init__(self, fallback: TextIO) -> None:
        super().__init__()
        self._fallback = fallback
        self._handlers: dict[int, LineHandler] = {}
        self._partial: dict[int, str] = {}
        self._lock = threading.Lock()

    def route_current_thread(self, handler: LineHandler) -> None:
        """Send the calling thread's writes to `handler`, one line at a time."""
        with self._lock:
            self._handlers[threading.get_ident()] = handler

    def unroute_current_thread(self) -> None:
        """Stop routing the calling thread; hand over any unfinished line first."""
        ident = threading.get_ident()
        with self._lock:
            handler = self._handlers.pop(ident, None)
            rest = self._partial.pop(ident, "")
        if handler is not None and rest:
            handler(rest)

    def write(self, text: str) -> int:
        """Write `text`: to the thread's handler line by line, or to the fallback stream."""
        ident = threading.get_ident()
        lines: list[str] = []
        with self._lock:
            handler = self._handlers.get(ident)
            if handler is not None:
                *lines, rest = (self._partial.get(ident, "") + text).split("\n")
                self._partial[ident] = rest
        if handler is None:
            return self._fallback.write(text)
        for line in lines:
            handler(line)
        return len(text)

    def flush(self) -> None:
        """Flush the fallback stream."""
        self._fallback.flush()

    def fileno(self) -> int:
        """Return the fallback stream's descriptor (writes through it are not routed)."""
        return self._fallback.fileno()

    @property
    def buffer(self) -> object:
        """Return the fallback stream's byte buffer (bytes written there are not routed)."""
        return getattr(self._fallback, "buffer", None)

    def isatty(self) -> bool:
        """Return False: node output is prefixed, never a terminal of its own."""
        return False

    @property
    def encoding(self) -> str:  # type: ignore[override]
        """Return the fallback stream's encoding."""
        return getattr(self._fallback, "encoding", "utf-8")

    def writable(self) -> bool:
        """Return True."""
        return True
