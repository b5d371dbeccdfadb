"""A Zenoh router that ar4sim processes and ROS 2 nodes on rmw_zenoh both join (`ar4sim router`).

It stands in for `ros2 run rmw_zenoh_cpp rmw_zenohd`: Zenoh's router mode, configured as
rmw_zenohd's default router configuration is (multicast scouting off, gossip on without multihop,
timestamps, queries that may take ten minutes), listening on loopback unless told otherwise.
A configuration file (`--config`, else `ZENOH_ROUTER_CONFIG_URI`) replaces those defaults;
`ZENOH_CONFIG_OVERRIDE` entries apply last, as rmw_zenoh applies them. The security settings
(`security.RouterSecurity`: TLS, users, access control) are added on top.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ar4sim.graph.transport import (
    DEFAULT_ROUTER,
    OVERRIDE_ENV,
    TransportError,
    apply_override,
    check_endpoint,
    config_from_file,
    config_path,
    insert_entries,
)

if TYPE_CHECKING:
    import zenoh

    from ar4sim.graph.security import RouterSecurity

ROUTER_CONFIG_ENV = "ZENOH_ROUTER_CONFIG_URI"

# rmw_zenohd's defaults, in Zenoh's own key paths (see DEFAULT_RMW_ZENOH_ROUTER_CONFIG.json5).
ROUTER_DEFAULTS: dict[str, Any] = {
    "mode": "router",
    "connect/endpoints": [],
    "scouting/multicast/enabled": False,
    "scouting/gossip/enabled": True,
    "scouting/gossip/multihop": False,
    "timestamping/enabled": True,
    "queries_default_timeout": 600000,
}


@dataclass(frozen=True)
class RouterSettings:
    """What `ar4sim router` opens: where it listens, from which configuration, how secured."""

    listen: tuple[str, ...] = (DEFAULT_ROUTER,)
    config_file: str | None = None
    override: str = ""
    security: RouterSecurity | None = None
    connect: tuple[str, ...] = field(default=())

    @classmethod
    def build(cls, listen: Sequence[str] = (), config_file: str | None = None,
              connect: Sequence[str] = (), security: RouterSecurity | None = None,
              ) -> RouterSettings:
        """Return checked settings; the environment fills what the arguments leave out."""
        file = config_file or os.environ.get(ROUTER_CONFIG_ENV) or None
        if file is not None:
            config_path(file, _what(file))
        listen = tuple(listen) or (() if file else (DEFAULT_ROUTER,))
        for endpoint in (*listen, *connect):
            check_endpoint(endpoint, "--listen/--connect")
        from ar4sim.graph.security import RouterSecurity

        # Checked even without security settings: a tls/ endpoint needs a certificate.
        (security or RouterSecurity()).check(listen)
        return cls(listen, file, os.environ.get(OVERRIDE_ENV, ""), security, tuple(connect))

    def zenoh_config(self) -> zenoh.Config:
        """Return the router's Zenoh configuration."""
        import zenoh

        if self.config_file is not None:
            config = config_from_file(self.config_file, _what(self.config_file))
            insert_entries(config, {"mode": "router"})
        else:
            config = zenoh.Config()
            insert_entries(config, ROUTER_DEFAULTS)
        if self.listen:
            insert_entries(config, {"listen/endpoints": list(self.listen)})
        if self.connect:
            insert_entries(config, {"connect/endpoints": list(self.connect)})
        if self.security is not None:
            insert_entries(config, self.security.entries())
        apply_override(config, self.override)
        return config


def _what(path: str) -> str:
    return f"router configuration {path!r}"


class Router:
    """One running Zenoh router; `close` stops it."""

    def __init__(self, settings: RouterSettings) -> None:
        import zenoh

        self.settings = settings
        try:
            self.session = zenoh.open(settings.zenoh_config())
        except zenoh.ZError as exc:
            raise TransportError(f"the router cannot start on "
                                 f"{', '.join(settings.listen)}: {exc}") from exc
        self.zid = str(self.session.info.zid())

    def links(self) -> tuple[int, int]:
        """Return how many peers and routers are linked to it now."""
        info = self.session.info
        return len(list(info.peers_zid())), len(list(info.routers_zid()))

    def close(self) -> None:
        """Stop routing."""
        self.session.close()
