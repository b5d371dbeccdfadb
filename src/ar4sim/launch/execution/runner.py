"""The contract between ExecuteProcess and what it runs: an OS process or an embedded node."""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

OutputCallback = Callable[[int, str], None]
"""Called with (fd, line): fd 1 for stdout, 2 for stderr; the line without its newline."""


class Runner(Protocol):
    """One run of a program: started once, signalled, awaited."""

    pid: int

    async def start(self, on_output: OutputCallback) -> None:
        """Start the program; return once it counts as started (raise if it cannot start)."""

    async def wait(self) -> int:
        """Return the exit code once the program has ended (negative: killed by that signal)."""

    def send_signal(self, signum: int) -> bool:
        """Ask the program to stop with `signum`; return whether it can still act on it."""
