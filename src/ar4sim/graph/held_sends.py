"""Sends to other processes, held on one thread for a moment and then sent together.

A Zenoh put onto an idle link wakes the session's transmit thread. On a busy machine that
thread then preempts the sender, which costs the world thread about 40 µs per message in the
shipped launch, against about 2 µs for puts made back to back. The world's loop therefore
holds its sends for one batch of steps (`Context.held_sends.hold()` around it). The messages it
publishes meanwhile reach this process's subscriptions at once, as always, and reach other
processes together at the end of the batch, in the order they were published.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.graph.publisher import Publisher


class _Box(threading.local):
    held: list[tuple[Publisher, bytes]] | None = None
    """The sends held on this thread, or None when it sends at once."""


class HeldSends:
    """One Context's held sends, per thread."""

    def __init__(self) -> None:
        self.box = _Box()

    @contextmanager
    def hold(self) -> Iterator[None]:
        """Hold this thread's sends to other processes until the block ends, then send them.

        A block inside a block joins the outer one. Sends fail at the end as they would have
        at once: each publisher warns once and the rest still go.
        """
        box = self.box
        if box.held is not None:
            yield
            return
        held: list[tuple[Publisher, bytes]] = []
        box.held = held
        try:
            yield
        finally:
            box.held = None
            for publisher, payload in held:
                publisher._send_now(payload)
