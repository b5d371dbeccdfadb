"""Taking the router endpoint over when the process that held it exits.

Without a router, the endpoint (`tcp/127.0.0.1:7447`) is held by whichever long-lived process
opened it first. The processes that joined keep their direct links when it exits, but a process
that starts afterwards would find nothing on the endpoint, and an rmw_zenoh node cannot find the
graph any other way. So every long-lived process that does not hold the endpoint watches it and,
within a second of it coming free, opens it again: a second Zenoh session of its own, a peer that
only listens there. Newcomers connect to it, and gossip tells them of every other session, as
it did when the first holder was there. Two watchers racing for the port are told apart by the
operating system: one listens, the other keeps watching.
"""

from __future__ import annotations

import logging
import threading
from typing import TYPE_CHECKING, Any

from ar4sim.graph.transport import TransportSettings, peer_config, router_port_free

if TYPE_CHECKING:
    import zenoh

_log = logging.getLogger("ar4sim.graph")
WATCH_PERIOD_S = 0.25


class Standby:
    """Watch the router endpoint from a thread; hold it whenever nothing else does."""

    def __init__(self, settings: TransportSettings, period_s: float = WATCH_PERIOD_S) -> None:
        self._settings = settings
        self._period_s = period_s
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._relay: zenoh.Session | None = None
        self.takeovers = 0
        self._thread = threading.Thread(target=self._watch, name="meeting point standby",
                                        daemon=True)

    @property
    def holds(self) -> bool:
        """Return whether this process now holds the endpoint."""
        return self._relay is not None

    def start(self) -> None:
        """Start watching."""
        self._thread.start()

    def _watch(self) -> None:
        while not self._stop.wait(self._period_s):
            if self._relay is None and router_port_free(self._settings):
                self._take()

    def _take(self) -> None:
        import zenoh

        settings = self._settings
        config: Any = peer_config([settings.router_listen_endpoint()], [])
        try:
            relay = zenoh.open(config)
        except zenoh.ZError as exc:  # another watcher was quicker: keep watching
            _log.debug("taking %s over failed: %s", settings.router_endpoint, exc)
            return
        with self._lock:
            if self._stop.is_set():
                relay.close()
                return
            self._relay = relay
            self.takeovers += 1
        _log.info("took the router endpoint %s over (its holder left)",
                  settings.router_endpoint)

    def close(self) -> None:
        """Stop watching and give the endpoint up."""
        self._stop.set()
        if self._thread.is_alive() and self._thread is not threading.current_thread():
            self._thread.join(2.0)
        with self._lock:
            relay, self._relay = self._relay, None
        if relay is not None:
            relay.close()
