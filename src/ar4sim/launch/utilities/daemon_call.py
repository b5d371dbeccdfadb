"""Run a blocking call (a wait on the graph) off the event loop, in a daemon thread.

A launch action that waits for a service (loading composable nodes, changing a lifecycle
node's state) must not block the loop, and must not keep the interpreter alive either when the
launch is dropped without a shutdown: the loop's default executor joins its threads at exit,
so a wait that never ends there hangs the process. A daemon thread does not.
"""

from __future__ import annotations

import asyncio
import threading
from collections.abc import Callable
from typing import Any


def call_in_daemon_thread(
    loop: asyncio.AbstractEventLoop, name: str, function: Callable[..., Any], *args: Any
) -> asyncio.Future[Any]:
    """Return a future of `loop` that gets `function(*args)`'s result, run in a daemon thread."""
    future: asyncio.Future[Any] = loop.create_future()

    def run() -> None:
        try:
            outcome: tuple[bool, Any] = (True, function(*args))
        except BaseException as exc:  # noqa: BLE001 - handed to whoever awaits the future
            outcome = (False, exc)

        def deliver() -> None:
            if future.done():
                return  # cancelled meanwhile
            ok, value = outcome
            if ok:
                future.set_result(value)
            else:
                future.set_exception(value)

        try:
            loop.call_soon_threadsafe(deliver)
        except RuntimeError:
            pass  # the loop is closed: nobody waits for the answer any more

    threading.Thread(target=run, name=name, daemon=True).start()
    return future
