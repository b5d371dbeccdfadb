"""Run a registered executable inside the launch's process, in a thread of its own.

"Started", for an embedded node, means: its main has been entered, and then it either set
`RunContext.ready`, ran for `STARTED_AFTER_S` without returning, or returned. Stopping sets
`RunContext.shutdown`; a thread cannot be killed, so a node that ignores it is left behind
(a daemon thread) once the kill timeout has passed, and the launch says so.
"""

from __future__ import annotations

import asyncio
import signal
import threading
import traceback
from typing import TYPE_CHECKING

from ar4sim.launch.execution.runner import OutputCallback

if TYPE_CHECKING:
    from ar4sim.launch.execution.thread_output import ThreadRoutedStream
    from ar4sim.nodes.registry import Main, RunContext

STARTED_AFTER_S = 0.05
"""How long a node's main must run, without signalling readiness, to count as started."""


class EmbeddedNode:
    """A registered executable's main, run in a daemon thread with a RunContext."""

    def __init__(
        self,
        main: Main,
        run_context: RunContext,
        *,
        name: str,
        stdout: ThreadRoutedStream,
        stderr: ThreadRoutedStream,
    ) -> None:
        import os

        self.pid = os.getpid()
        self.main = main
        self.run_context = run_context
        self.name = name
        self._stdout = stdout
        self._stderr = stderr
        self._entered = threading.Event()
        self._done: asyncio.Future[int] | None = None
        self.abandoned = False

    def _target(self, loop: asyncio.AbstractEventLoop, on_output: OutputCallback) -> None:
        def emit(fd: int, line: str) -> None:
            # Output is handled on the launch's event loop, in the order it was written.
            if not loop.is_closed():
                loop.call_soon_threadsafe(on_output, fd, line)

        self._stdout.route_current_thread(lambda line: emit(1, line))
        self._stderr.route_current_thread(lambda line: emit(2, line))
        code = 1
        try:
            self._entered.set()
            code = int(self.main(self.run_context) or 0)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        except BaseException:  # a node's crash is its exit code 1, shown like a process's
            for line in traceback.format_exc().rstrip().splitlines():
                emit(2, line)
        finally:
            self._stdout.unroute_current_thread()
            self._stderr.unroute_current_thread()
            done = self._done
            if done is not None and not loop.is_closed():
                loop.call_soon_threadsafe(_resolve, done, code)

    async def start(self, on_output: OutputCallback) -> None:
        """Start the thread; return once the node counts as started (see the module doc)."""
        loop = asyncio.get_running_loop()
        self._done = loop.create_future()
        thread = threading.Thread(
            target=self._target, args=(loop, on_output), name=self.name, daemon=True
        )
        thread.start()
        while not self._entered.is_set() and not self._done.done():
            await asyncio.sleep(0.001)
        waited = 0.0
        while waited < STARTED_AFTER_S and not self._done.done():
            if self.run_context.ready.is_set():
                break
            await asyncio.sleep(0.005)
            waited += 0.005

    async def wait(self) -> int:
        """Return the node's exit code once its main has returned (or it was abandoned)."""
        assert self._done is not None
        return await self._done

    def send_signal(self, signum: int) -> bool:
        """SIGINT and SIGTERM set the shutdown event; SIGKILL abandons the thread."""
        if self._done is None or self._done.done():
            return False
        if signum == signal.SIGKILL:
            self.abandoned = True
            _resolve(self._done, -signal.SIGKILL)
            return False
        self.run_context.shutdown.set()
        return True


def _resolve(future: asyncio.Future[int], code: int) -> None:
    if not future.done():
        future.set_result(code)
