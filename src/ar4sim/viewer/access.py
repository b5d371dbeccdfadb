"""Who may open the viewer: on loopback anyone on this machine; beyond it, only with its token.

The viewer drives arms, so a page served on `0.0.0.0` or a LAN address answers only requests that
carry a secret token: `?token=` in the address (the one printed at start), or the cookie the page
gets with it. The check stands in front of viser's HTTP handler, in the `process_request` hook of
the `websockets` server that viser starts, so a refused websocket is never opened: no scene, no
panels, no commands. Every client needs the token once the socket listens beyond loopback, those on
this machine included: a shared machine's other users, and SSH tunnels or proxies, reach it from
127.0.0.1 too.
"""

from __future__ import annotations

import hmac
import http
import ipaddress
import os
import re
import secrets
import socket
import threading
from collections.abc import Awaitable, Callable, Iterable, Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from urllib.parse import parse_qs, urlsplit

from ar4sim.viewer.errors import ViewerError

if TYPE_CHECKING:
    from websockets.asyncio.server import ServerConnection
    from websockets.datastructures import Headers
    from websockets.http11 import Request, Response

    ProcessRequest = Callable[
        [ServerConnection, Request], Awaitable[Response | None] | Response | None
    ]

TOKEN_ENV = "AR4SIM_VIEWER_TOKEN"
TOKEN_PARAM = "token"
COOKIE_PREFIX = "ar4sim_viewer_"
MIN_TOKEN_CHARS = 16
# Characters that stand in a URL's query and a cookie's value as they are, unescaped.
_TOKEN_CHARS = re.compile(r"[A-Za-z0-9._~-]+")
_REFUSED = ("403 Forbidden: this viewer listens beyond loopback and needs its token: open the "
            "address rviz2 printed at start (it ends in /?token=...)\n")
_FOREIGN_ORIGIN = ("403 Forbidden: a page of another site ({origin}) may not open this viewer's "
                   "websocket; open the viewer's own address\n")
# One patch of websockets' `serve` at a time: see `TokenGate.start`.
_START_LOCK = threading.Lock()

ServerT = TypeVar("ServerT")


def is_loopback_only(host: str) -> bool:
    """Return whether a socket bound to `host` can be reached from this machine alone."""
    name = host.strip().removeprefix("[").removesuffix("]")
    if not name:
        return False  # "" binds every address
    try:
        return ipaddress.ip_address(name).is_loopback
    except ValueError:
        pass
    try:  # a name binds every address it resolves to
        found = {info[4][0] for info in socket.getaddrinfo(name, None)}
    except OSError:
        return False
    return bool(found) and all(
        ipaddress.ip_address(str(address).partition("%")[0]).is_loopback for address in found
    )


def resolve_token(given: str | None, environ: Mapping[str, str] = os.environ) -> str:
    """Return `given`, else `AR4SIM_VIEWER_TOKEN` if set, else a fresh random token."""
    if given is None:
        token, source = environ.get(TOKEN_ENV, ""), TOKEN_ENV
        if not token:
            return secrets.token_urlsafe(24)
    else:
        token, source = given, "the viewer's token"
    if len(token) < MIN_TOKEN_CHARS or not _TOKEN_CHARS.fullmatch(token):
        raise ViewerError(
            f"{source} must be {MIN_TOKEN_CHARS} or more of the characters A-Z a-z 0-9 . _ ~ - "
            f"(it has {len(token)} characters"
            + ("" if _TOKEN_CHARS.fullmatch(token) else ", some of them of other kinds")
            + f"); unset {TOKEN_ENV} to get a fresh token at each start"
        )
    return token


class TokenGate:
    """The token check of a viewer that listens beyond loopback."""

    def __init__(self, token: str) -> None:
        self.token = token
        self._token_bytes = token.encode()

    @property
    def query(self) -> str:
        """Return what follows the page's address: `?token=<token>`."""
        return f"?{TOKEN_PARAM}={self.token}"

    def cookie_name(self, port: int) -> str:
        """Return the cookie's name: one per port, so that two viewers of one host coexist."""
        return f"{COOKIE_PREFIX}{port}"

    def matches(self, candidate: str) -> bool:
        """Return whether `candidate` is the token, in a time that tells nothing of how close."""
        return hmac.compare_digest(candidate.encode("utf-8", "replace"), self._token_bytes)

    def refusal(self, path: str, headers: Headers, port: int) -> str | None:
        """Return why the request for `path` is refused (an HTTP body), or None to let it in."""
        if any(self.matches(t) for t in parse_qs(urlsplit(path).query).get(TOKEN_PARAM, [])):
            return None
        if not any(self.matches(c) for c in _cookies(headers.get_all("Cookie"),
                                                     self.cookie_name(port))):
            return _REFUSED
        # The cookie rides along with any request the browser makes to this address, even one
        # that another site's script starts: a websocket admitted by cookie alone must come from
        # the viewer's own page (browsers send Origin on websockets; scripts may send none).
        origin = headers.get("Origin")
        upgrade = headers.get("Upgrade", "").lower() == "websocket"
        own = headers.get("Host", "").lower()
        if upgrade and origin is not None and urlsplit(origin.lower()).netloc != own:
            return _FOREIGN_ORIGIN.format(origin=origin)
        return None

    def guard(self, inner: ProcessRequest | None) -> ProcessRequest:
        """Return `inner` (viser's file server) with the token check in front of it."""

        async def process_request(connection: ServerConnection,
                                  request: Request) -> Response | None:
            port = int(connection.local_address[1])
            refusal = self.refusal(request.path, request.headers, port)
            if refusal is not None:
                return connection.respond(http.HTTPStatus.FORBIDDEN, refusal)
            response = inner(connection, request) if inner is not None else None
            if isinstance(response, Awaitable):
                response = await response
            if response is not None and response.status_code == http.HTTPStatus.OK:
                # The page opens its websocket at its address without the query: the cookie
                # carries the token there, and across reloads.
                response.headers["Set-Cookie"] = (f"{self.cookie_name(port)}={self.token}; "
                                                  "Path=/; HttpOnly; SameSite=Strict")
            return response

        return process_request

    def start(self, start: Callable[[], ServerT], port_of: Callable[[ServerT], int],
              stop: Callable[[ServerT], None]) -> ServerT:
        """Return the server that `start` makes, its HTTP and websocket requests behind the check.

        viser makes its `websockets` server inside its own thread and keeps it out of reach, so
        while `start` runs, `websockets.asyncio.server.serve` is wrapped to put the check into
        the `process_request` that viser passes it: in place before the socket accepts anyone.
        The wrap is undone before this returns; should viser start its server some other way,
        the server is stopped and this raises rather than serve beyond loopback unguarded.
        """
        import websockets.asyncio.server as ws_server

        original = ws_server.serve
        guarded: list[Any] = []

        def serve(handler: Any, *args: Any, process_request: Any = None, **kwargs: Any) -> Any:
            if not getattr(process_request, "__module__", "").startswith("viser."):
                return original(handler, *args, process_request=process_request, **kwargs)
            starter = original(handler, *args, process_request=self.guard(process_request),
                               **kwargs)
            guarded.append(starter.server)
            return starter

        with _START_LOCK:
            ws_server.serve = serve  # type: ignore[misc,assignment]
            try:
                server = start()
            finally:
                ws_server.serve = original  # type: ignore[misc]
        if port_of(server) not in _listening_ports(guarded):
            stop(server)
            raise ViewerError(
                "the viewer's token check could not be put in front of viser's server (this "
                "viser starts it some other way), so it does not serve beyond loopback; use "
                "--host 127.0.0.1 and an SSH tunnel to reach it from elsewhere"
            )
        return server


def _cookies(headers: Iterable[str], name: str) -> list[str]:
    """Return the values of the cookies called `name` in `Cookie` header values."""
    values: list[str] = []
    for header in headers:
        for pair in header.split(";"):
            key, sep, value = pair.strip().partition("=")
            if sep and key == name:
                values.append(value.strip().strip('"'))
    return values


def _listening_ports(servers: Iterable[Any]) -> set[int]:
    """Return the ports that the `websockets` servers in `servers` listen on."""
    ports: set[int] = set()
    for server in servers:
        listening = getattr(server, "server", None)  # set only once its socket is bound
        if listening is not None and listening.is_serving():
            ports.update(int(sock.getsockname()[1]) for sock in listening.sockets)
    return ports
