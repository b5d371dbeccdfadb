"""How a process joins the graph: one Zenoh session, and the router it opens or joins.

The first process on a host listens on the router endpoint (`tcp/127.0.0.1:7447`, or
`AR4SIM_ROUTER`) and so becomes the meeting point; a process that finds the port taken connects
to it instead. Every session also listens on an ephemeral loopback port and gossips, so that once
processes have met they talk over direct links: if the process holding the router port exits,
the others stay connected to each other, keep retrying the endpoint, and rejoin whichever process
opens it next.

Listening beyond loopback is opt-in: `Context(listen_all_interfaces=True)` or
`AR4SIM_LISTEN_ALL=1` makes the router port (and the direct-link port) listen on every interface.
"""

from __future__ import annotations

import json
import logging
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ar4sim.graph.errors import GraphError

if TYPE_CHECKING:
    import zenoh

DEFAULT_ROUTER = "tcp/127.0.0.1:7447"
ROUTER_ENV = "AR4SIM_ROUTER"
LISTEN_ALL_ENV = "AR4SIM_LISTEN_ALL"
_TRUE = ("1", "true", "yes", "on")
_log = logging.getLogger("ar4sim.graph")


class TransportError(GraphError):
    """The Zenoh session could not be opened."""


@dataclass(frozen=True)
class TransportSettings:
    """Where this process meets the others."""

    router_endpoint: str = DEFAULT_ROUTER
    listen_all_interfaces: bool = False

    @classmethod
    def from_env(
        cls, router_endpoint: str | None = None, listen_all_interfaces: bool | None = None
    ) -> TransportSettings:
        """Return settings from the arguments, else `AR4SIM_ROUTER`/`AR4SIM_LISTEN_ALL`."""
        endpoint = router_endpoint or os.environ.get(ROUTER_ENV) or DEFAULT_ROUTER
        if listen_all_interfaces is None:
            listen_all_interfaces = os.environ.get(LISTEN_ALL_ENV, "").lower() in _TRUE
        _check_endpoint(endpoint)
        return cls(endpoint, listen_all_interfaces)

    def router_listen_endpoint(self) -> str:
        """Return the endpoint the router-holding process listens on."""
        if not self.listen_all_interfaces:
            return self.router_endpoint
        proto, _, address = self.router_endpoint.partition("/")
        port = address.rpartition(":")[2]
        return f"{proto}/0.0.0.0:{port}"

    def direct_listen_endpoint(self) -> str:
        """Return the ephemeral endpoint every session listens on for direct links."""
        return "tcp/0.0.0.0:0" if self.listen_all_interfaces else "tcp/127.0.0.1:0"


def _check_endpoint(endpoint: str) -> None:
    proto, sep, address = endpoint.partition("/")
    host, colon, port = address.rpartition(":")
    if not sep or proto not in ("tcp", "udp", "quic", "tls") or not colon or not port.isdigit():
        raise TransportError(
            f"router endpoint {endpoint!r} is not of the form 'tcp/<host>:<port>' "
            f"(e.g. {DEFAULT_ROUTER}); set it with the {ROUTER_ENV} environment variable"
        )
    _ = host


def _config(listen: list[str], connect: list[str]) -> zenoh.Config:
    import zenoh

    config = zenoh.Config()
    entries: dict[str, Any] = {
        "mode": "peer",
        "listen/endpoints": listen,
        "connect/endpoints": connect,
        "scouting/multicast/enabled": False,
        "scouting/gossip/enabled": True,
        "timestamping/enabled": True,
        # Retry the router endpoint often, so a restarted meeting point is rejoined quickly.
        "connect/retry": {
            "period_init_ms": 250,
            "period_max_ms": 1000,
            "period_increase_factor": 2,
        },
    }
    for key, value in entries.items():
        config.insert_json5(key, json.dumps(value))
    return config


def open_session(settings: TransportSettings) -> tuple[zenoh.Session, bool]:
    """Open this process's session; return it and whether it holds the router endpoint."""
    import zenoh

    router_listen = settings.router_listen_endpoint()
    try:
        return zenoh.open(_config([router_listen], [])), True
    except zenoh.ZError as exc:
        if "in use" not in str(exc).lower() and "address" not in str(exc).lower():
            raise TransportError(
                f"cannot listen on router endpoint {router_listen}: {exc}"
            ) from exc
    try:
        session = zenoh.open(
            _config([settings.direct_listen_endpoint()], [settings.router_endpoint])
        )
    except zenoh.ZError as exc:
        raise TransportError(
            f"the router endpoint {settings.router_endpoint} is taken but cannot be joined: "
            f"{exc}; set {ROUTER_ENV} to another endpoint"
        ) from exc
    if not session.info.peers_zid() and not session.info.routers_zid():
        _log.warning(
            "%s is taken by something that does not answer as Zenoh; this process runs on its "
            "own until it can join (set %s to another endpoint to meet other processes)",
            settings.router_endpoint,
            ROUTER_ENV,
        )
    return session, False
