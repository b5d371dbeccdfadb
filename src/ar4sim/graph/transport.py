"""How a process joins the graph: one Zenoh session, and the meeting point it opens or joins.

On one host, without a router, the first long-lived process listens on the router endpoint
(`tcp/127.0.0.1:7447`, or `AR4SIM_ROUTER`) and so becomes the meeting point; a process that
finds the port taken connects to it instead. Every session also listens on an ephemeral
loopback port and gossips, so that once processes have met they talk over direct links. When the
process holding the endpoint exits, the others stay connected to each other, keep retrying the
endpoint, and a long-lived one takes it over (`meeting_point.Standby`), so that a process that
joins later (an rmw_zenoh node among them) still finds the graph.

Short-lived commands (the CLI's verbs) are *visitors*: they hold the endpoint only when nobody
else does (two commands in two terminals still meet), and never take it over. One that took it
while a launch was starting leaves it to the launch when it exits: the launch takes it over.

A router endpoint that is not on this host (another machine's `ar4sim router`), or one that
uses TLS, is joined in Zenoh's client mode: everything goes through that router, which relays to
and from clients, and which enforces its TLS, users and access control on what crosses
(`security`). `AR4SIM_TLS_ROOT_CA` names the authority that signed the router's certificate,
`AR4SIM_USER`/`AR4SIM_PASSWORD` the user this process joins as.

The session's configuration can also come from where rmw_zenoh reads it: a whole JSON5 file
named by `ZENOH_SESSION_CONFIG_URI`, and `ZENOH_CONFIG_OVERRIDE='key/path=value;…'` applied last.

Listening beyond loopback is opt-in: `Context(listen_all_interfaces=True)` or
`AR4SIM_LISTEN_ALL=1` makes the router port (and the direct-link port) listen on every interface.
"""

from __future__ import annotations

import ipaddress
import json
import logging
import os
import socket
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ar4sim.graph.errors import GraphError

if TYPE_CHECKING:
    import zenoh

DEFAULT_ROUTER = "tcp/127.0.0.1:7447"
ROUTER_ENV = "AR4SIM_ROUTER"
LISTEN_ALL_ENV = "AR4SIM_LISTEN_ALL"
SESSION_CONFIG_ENV = "ZENOH_SESSION_CONFIG_URI"
OVERRIDE_ENV = "ZENOH_CONFIG_OVERRIDE"
TLS_ROOT_CA_ENV = "AR4SIM_TLS_ROOT_CA"
USER_ENV = "AR4SIM_USER"
PASSWORD_ENV = "AR4SIM_PASSWORD"
_PROTOCOLS = ("tcp", "udp", "quic", "tls")
_TRUE = ("1", "true", "yes", "on")
_log = logging.getLogger("ar4sim.graph")


class TransportError(GraphError):
    """The Zenoh session could not be opened."""


@dataclass(frozen=True)
class TransportSettings:
    """Where this process meets the others, and how."""

    router_endpoint: str = DEFAULT_ROUTER
    listen_all_interfaces: bool = False
    visitor: bool = False
    """A short-lived process: never takes the meeting point over when its holder leaves."""
    session_config_file: str | None = None
    """A whole Zenoh session configuration (JSON5) to use instead of ar4sim's."""
    config_override: str = ""
    """`key/path=json5;…` entries applied on top of the configuration, as rmw_zenoh does."""
    tls_root_ca: str | None = None
    """The authority that signed a TLS router's certificate."""
    user: str | None = None
    password: str | None = None

    @classmethod
    def from_env(
        cls, router_endpoint: str | None = None, listen_all_interfaces: bool | None = None,
        visitor: bool = False,
    ) -> TransportSettings:
        """Return settings from the arguments, else from the environment.

        `AR4SIM_ROUTER`, `AR4SIM_LISTEN_ALL`, and rmw_zenoh's `ZENOH_SESSION_CONFIG_URI` and
        `ZENOH_CONFIG_OVERRIDE`.
        """
        endpoint = router_endpoint or os.environ.get(ROUTER_ENV) or DEFAULT_ROUTER
        if listen_all_interfaces is None:
            listen_all_interfaces = os.environ.get(LISTEN_ALL_ENV, "").lower() in _TRUE
        check_endpoint(endpoint, ROUTER_ENV)
        override = os.environ.get(OVERRIDE_ENV, "")
        parse_override(override)  # refused here, with the entry named, not at open
        root_ca = os.environ.get(TLS_ROOT_CA_ENV) or None
        if root_ca is not None and not Path(root_ca).is_file():
            raise TransportError(f"{TLS_ROOT_CA_ENV}={root_ca!r}: no such file")
        user, password = os.environ.get(USER_ENV) or None, os.environ.get(PASSWORD_ENV)
        if (user is None) != (password is None):
            raise TransportError(f"set both {USER_ENV} and {PASSWORD_ENV} to join as a user "
                                 "(or neither)")
        return cls(endpoint, listen_all_interfaces, visitor,
                   os.environ.get(SESSION_CONFIG_ENV) or None, override, root_ca, user,
                   password)

    @property
    def router_host(self) -> str:
        """Return the host part of the router endpoint (brackets of IPv6 removed)."""
        return _split(self.router_endpoint)[1]

    @property
    def router_port(self) -> int:
        """Return the port of the router endpoint."""
        return _split(self.router_endpoint)[2]

    def router_is_local(self) -> bool:
        """Return whether the router endpoint is an address of this host."""
        return is_local_host(self.router_host)

    def joins_as_client(self) -> bool:
        """Return whether this process joins through the router alone (TLS, or another host)."""
        return self.router_endpoint.startswith("tls/") or not self.router_is_local()

    def security_entries(self) -> dict[str, Any]:
        """Return the configuration entries of this process's TLS authority and user."""
        entries: dict[str, Any] = {}
        if self.tls_root_ca is not None:
            entries["transport/link/tls/root_ca_certificate"] = self.tls_root_ca
        if self.user is not None:
            entries["transport/auth/usrpwd/user"] = self.user
            entries["transport/auth/usrpwd/password"] = self.password
        return entries

    def router_listen_endpoint(self) -> str:
        """Return the endpoint the router-holding process listens on."""
        if not self.listen_all_interfaces:
            return self.router_endpoint
        proto, _, _ = _split(self.router_endpoint)
        return f"{proto}/0.0.0.0:{self.router_port}"

    def direct_listen_endpoint(self) -> str:
        """Return the ephemeral endpoint every session listens on for direct links."""
        return "tcp/0.0.0.0:0" if self.listen_all_interfaces else "tcp/127.0.0.1:0"


def _split(endpoint: str) -> tuple[str, str, int]:
    proto, _, address = endpoint.partition("/")
    address = address.split("#", 1)[0]  # Zenoh's endpoint configuration suffix
    host, _, port = address.rpartition(":")
    return proto, host.strip("[]"), int(port)


def check_endpoint(endpoint: str, where: str) -> None:
    """Raise TransportError unless `endpoint` reads `<proto>/<host>:<port>`."""
    proto, sep, address = endpoint.partition("/")
    host, colon, port = address.split("#", 1)[0].rpartition(":")
    if not sep or proto not in _PROTOCOLS or not colon or not host or not port.isdigit() \
            or not 0 < int(port) < 65536:
        raise TransportError(
            f"endpoint {endpoint!r} ({where}) is not of the form 'tcp/<host>:<port>' "
            f"(e.g. {DEFAULT_ROUTER}; protocols: {', '.join(_PROTOCOLS)}); set it with the "
            f"{ROUTER_ENV} environment variable"
        )


def is_local_host(host: str) -> bool:
    """Return whether `host` names this machine (loopback, or an address it can bind)."""
    if host in ("localhost", ""):
        return True
    try:
        address = ipaddress.ip_address(host)
    except ValueError:
        try:
            host = socket.gethostbyname(host)
            address = ipaddress.ip_address(host)
        except (OSError, ValueError):
            return False
    if address.is_loopback or address.is_unspecified:
        return True
    return _binds(host, 0)  # only an address of one of this host's interfaces binds


def _binds(host: str, port: int, *, reuse_address: bool = False) -> bool:
    """Return whether a TCP socket can bind `host`:`port` now (and let it go at once)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as probe:
        if reuse_address:
            probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((host, port))
        except OSError:
            return False
    return True


def parse_override(text: str) -> list[tuple[str, str]]:
    """Return the `(key/path, json5 value)` entries of a ZENOH_CONFIG_OVERRIDE text.

    Entries are separated by `;` outside quotes and brackets (a value may be a list).
    """
    entries: list[tuple[str, str]] = []
    depth, quote, start = 0, "", 0
    pieces: list[str] = []
    for i, ch in enumerate(text):
        if quote:
            if ch == quote and text[i - 1] != "\\":
                quote = ""
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == ";" and depth == 0:
            pieces.append(text[start:i])
            start = i + 1
    pieces.append(text[start:])
    for piece in pieces:
        if not piece.strip():
            continue
        key, eq, value = piece.partition("=")
        if not eq or not key.strip() or not value.strip():
            raise TransportError(
                f"{OVERRIDE_ENV} entry {piece.strip()!r} is not 'key/path=value' "
                f"(e.g. 'mode=\"client\";connect/endpoints=[\"tcp/10.0.0.2:7447\"]')"
            )
        entries.append((key.strip(), value.strip()))
    return entries


def apply_override(config: zenoh.Config, text: str, where: str = OVERRIDE_ENV) -> None:
    """Insert each `key/path=value` entry of `text` into `config`."""
    for key, value in parse_override(text):
        try:
            config.insert_json5(key, value)
        except Exception as exc:
            raise TransportError(f"{where}: cannot set {key} to {value}: {exc}") from exc


def peer_config(listen: list[str], connect: list[str]) -> zenoh.Config:
    """Return a peer session's configuration: loopback by default, gossip, timestamps."""
    return _config("peer", listen, connect)


def _config(mode: str, listen: list[str], connect: list[str]) -> zenoh.Config:
    import zenoh

    config = zenoh.Config()
    entries: dict[str, Any] = {
        "mode": mode,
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
    if mode == "client":
        # Only through the router: a client that gossip led to other hosts' sessions would
        # pass around what the router enforces.
        entries["scouting/gossip/autoconnect"] = {"router": [], "peer": ["router", "peer"],
                                                  "client": ["router"]}
    insert_entries(config, entries)
    return config


def insert_entries(config: zenoh.Config, entries: Mapping[str, Any]) -> None:
    """Set each `key/path` of `entries` in `config` to its value (written as JSON)."""
    for key, value in entries.items():
        config.insert_json5(key, json.dumps(value))


def _open(config: zenoh.Config, settings: TransportSettings) -> zenoh.Session:
    import zenoh

    insert_entries(config, settings.security_entries())
    apply_override(config, settings.config_override)
    return zenoh.open(config)


def open_session(settings: TransportSettings) -> tuple[zenoh.Session, bool]:
    """Open this process's session; return it and whether it holds the router endpoint."""
    import zenoh

    if settings.session_config_file:
        path = settings.session_config_file
        config = config_from_file(path, f"{SESSION_CONFIG_ENV}={path!r}")
        return _open(config, settings), False
    if settings.joins_as_client():
        try:
            return _open(_config("client", [], [settings.router_endpoint]), settings), False
        except zenoh.ZError as exc:
            raise TransportError(
                f"cannot reach the router at {settings.router_endpoint} ({ROUTER_ENV}): {exc}; "
                "start `ar4sim router --listen …` on that host first"
            ) from exc
    router_listen = settings.router_listen_endpoint()
    try:
        return _open(peer_config([router_listen], []), settings), True
    except zenoh.ZError as exc:
        if "in use" not in str(exc).lower() and "address" not in str(exc).lower():
            raise TransportError(
                f"cannot listen on router endpoint {router_listen}: {exc}"
            ) from exc
    try:
        session = _open(
            peer_config([settings.direct_listen_endpoint()], [settings.router_endpoint]),
            settings)
    except zenoh.ZError as exc:
        raise TransportError(
            f"the router endpoint {settings.router_endpoint} cannot be joined: "
            f"{exc}; set {ROUTER_ENV} to another endpoint"
        ) from exc
    if not session.info.peers_zid() and not session.info.routers_zid():
        _log.warning(
            "%s is taken by something that does not answer as Zenoh; this process runs on "
            "its own until it can join (set %s to another endpoint to meet other processes)",
            settings.router_endpoint,
            ROUTER_ENV,
        )
    return session, False


def config_path(path: str, what: str) -> Path:
    """Return the file a configuration path names (`file://` allowed); `what` names it in errors."""
    file = Path(path.removeprefix("file://"))
    if not file.is_file():
        raise TransportError(f"{what}: no such file")
    return file


def config_from_file(path: str, what: str) -> zenoh.Config:
    """Return the Zenoh configuration (JSON5) of the file at `path`, checked."""
    import zenoh

    file = config_path(path, what)
    try:
        return zenoh.Config.from_file(str(file))
    except Exception as exc:
        raise TransportError(f"{what}: not a Zenoh configuration: {exc}") from exc


def router_port_free(settings: TransportSettings) -> bool:
    """Return whether nothing listens on the router endpoint of this host now.

    Found by binding its address (as a listener would, reusing addresses) and letting go: no
    connection reaches the holder, so watching costs it nothing.
    """
    proto, host, port = _split(settings.router_listen_endpoint())
    return proto == "tcp" and _binds(host, port, reuse_address=True)
