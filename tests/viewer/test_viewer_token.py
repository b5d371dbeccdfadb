"""A viewer that listens beyond loopback lets in its page and websocket only with its token."""

from __future__ import annotations

import socket
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from dataclasses import dataclass
from http.client import HTTPResponse

import pytest
import viser
import websockets.asyncio.server
from websockets.exceptions import InvalidStatus
from websockets.sync.client import ClientConnection, connect
from websockets.typing import Subprotocol

from ar4sim.graph import Context
from ar4sim.viewer.access import TOKEN_ENV, TokenGate, is_loopback_only, resolve_token
from ar4sim.viewer.app import Viewer, ViewerOptions
from ar4sim.viewer.errors import ViewerError

from .browser import Browser, ensure_chromium

pytestmark = pytest.mark.timeout(60)

# Straight to the page: no proxy from the environment in between.
_DIRECT = urllib.request.build_opener(urllib.request.ProxyHandler({}))
_VISER = [Subprotocol(f"viser-v{viser.__version__}")]


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@dataclass
class Viewers:
    open: Viewer  # on 0.0.0.0: asks for the token
    local: Viewer  # on 127.0.0.1: asks for nothing


@pytest.fixture(scope="module")
def viewers() -> Iterator[Viewers]:
    serve_before = websockets.asyncio.server.serve
    context = Context()
    opened = Viewer(context, ViewerOptions(host="0.0.0.0", port=_port()))
    try:
        local = Viewer(context, ViewerOptions(port=_port()))
    except BaseException:
        opened.close()
        context.close()
        raise
    try:
        # The wrap that put the check in place is gone once the viewer has started.
        assert websockets.asyncio.server.serve is serve_before
        yield Viewers(opened, local)
    finally:
        local.close()
        opened.close()
        context.close()


def _get(url: str, cookie: str | None = None) -> tuple[int, bytes, HTTPResponse]:
    request = urllib.request.Request(url, headers={"Cookie": cookie} if cookie else {})
    try:
        reply: HTTPResponse = _DIRECT.open(request, timeout=10)
    except urllib.error.HTTPError as refused:
        return refused.code, refused.read(), refused  # type: ignore[return-value]
    with reply:
        return reply.status, reply.read(), reply


def _ws(viewer: Viewer, query: str = "", headers: dict[str, str] | None = None
        ) -> ClientConnection:
    return connect(f"ws://127.0.0.1:{viewer.server.get_port()}/{query}", subprotocols=_VISER,
                   additional_headers=headers, open_timeout=10, proxy=None)


def _refused_status(viewer: Viewer, query: str = "",
                    headers: dict[str, str] | None = None) -> tuple[int, bytes]:
    with pytest.raises(InvalidStatus) as refused:
        _ws(viewer, query, headers).close()
    return refused.value.response.status_code, refused.value.response.body


def _receives_the_scene(connection: ClientConnection) -> bool:
    with connection:
        assert connection.subprotocol == _VISER[0]
        return len(connection.recv(timeout=10)) > 0  # the scene's backlog, sent on connect


def _page_cookie(viewer: Viewer) -> str:
    status, _body, reply = _get(viewer.url)
    assert status == 200
    set_cookie = reply.headers["Set-Cookie"]
    assert set_cookie is not None, "the page came without the cookie that carries the token"
    assert "HttpOnly" in set_cookie and "SameSite=Strict" in set_cookie
    return str(set_cookie.split(";", 1)[0])


def test_the_page_without_the_token_is_refused_with_how_to_get_in(viewers: Viewers) -> None:
    base = f"http://127.0.0.1:{viewers.open.server.get_port()}/"
    for url in (base, base + "?token=" + "x" * 32, base + "index.html"):
        status, body, _reply = _get(url)
        assert status == 403, url
        text = body.decode()
        assert text.count("\n") == 1 and "token" in text and "printed at start" in text
        assert viewers.open.gate is not None and viewers.open.gate.token not in text


def test_the_printed_address_carries_the_token_and_serves_the_page(viewers: Viewers) -> None:
    gate = viewers.open.gate
    assert gate is not None
    port = viewers.open.server.get_port()
    assert viewers.open.url == f"http://127.0.0.1:{port}/?token={gate.token}"
    status, body, _reply = _get(viewers.open.url)
    assert status == 200 and b"<html" in body.lower()
    # The cookie it hands out lets the same browser in again without the query.
    status, body, _reply = _get(f"http://127.0.0.1:{port}/", cookie=_page_cookie(viewers.open))
    assert status == 200 and b"<html" in body.lower()
    status, _body, _reply = _get(f"http://127.0.0.1:{port}/", cookie=f"{gate.cookie_name(port)}="
                                 + "y" * len(gate.token))
    assert status == 403


def test_the_websocket_without_the_token_is_refused(viewers: Viewers) -> None:
    status, body = _refused_status(viewers.open)
    assert status == 403 and b"token" in body
    assert _refused_status(viewers.open, "?token=" + "z" * 32)[0] == 403
    # No client got as far as viser: nobody was handed the scene or the panels.
    assert viewers.open.server.get_clients() == {}


def test_the_websocket_with_the_token_gets_the_scene(viewers: Viewers) -> None:
    gate = viewers.open.gate
    assert gate is not None
    assert _receives_the_scene(_ws(viewers.open, gate.query))
    # As the page opens it: no query, the cookie, an Origin of the viewer's own address.
    port = viewers.open.server.get_port()
    own = {"Cookie": _page_cookie(viewers.open), "Origin": f"http://127.0.0.1:{port}"}
    assert _receives_the_scene(_ws(viewers.open, headers=own))


def test_another_sites_page_cannot_ride_the_cookie(viewers: Viewers) -> None:
    foreign = {"Cookie": _page_cookie(viewers.open), "Origin": "http://elsewhere.example"}
    status, body = _refused_status(viewers.open, headers=foreign)
    assert status == 403 and b"elsewhere.example" in body


def test_a_loopback_viewer_asks_for_no_token(viewers: Viewers) -> None:
    local = viewers.local
    assert local.gate is None
    assert local.url == f"http://127.0.0.1:{local.server.get_port()}/"
    status, body, reply = _get(local.url)
    assert status == 200 and b"<html" in body.lower() and reply.headers["Set-Cookie"] is None
    assert _receives_the_scene(_ws(local))


def _new_client(viewer: Viewer, known: set[int], timeout_s: float = 30.0) -> set[int]:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        ids = set(viewer.server.get_clients())
        if ids - known:
            return ids
        time.sleep(0.1)
    raise AssertionError(f"no page connected within {timeout_s} s; clients: {known}")


@pytest.mark.browser
@pytest.mark.timeout(120)
def test_a_browser_gets_in_with_the_printed_address_and_then_by_its_cookie(
    viewers: Viewers,
) -> None:
    browser = Browser(ensure_chromium())
    try:
        plain = f"http://127.0.0.1:{viewers.open.server.get_port()}/"
        browser.open(plain)
        assert "needs its token" in browser.evaluate("document.body.innerText")
        before = set(viewers.open.server.get_clients())
        browser.open(viewers.open.url)  # viser's own page, its websocket without the query
        first = _new_client(viewers.open, before)
        browser.open(plain)  # the cookie it was given lets it in again
        _new_client(viewers.open, first)
    finally:
        browser.close()


def test_which_hosts_are_loopback_only() -> None:
    for host in ("127.0.0.1", "127.8.9.10", "::1", "[::1]", "localhost"):
        assert is_loopback_only(host), host
    for host in ("0.0.0.0", "", "::", "192.168.1.20", "10.0.0.1"):
        assert not is_loopback_only(host), host


def test_the_token_comes_from_the_option_the_environment_or_chance() -> None:
    given = "a" * 16
    assert resolve_token(given, environ={TOKEN_ENV: "b" * 20}) == given
    assert resolve_token(None, environ={TOKEN_ENV: "b" * 20}) == "b" * 20
    fresh = {resolve_token(None, environ={}), resolve_token(None, environ={TOKEN_ENV: ""})}
    assert len(fresh) == 2 and all(len(token) >= 32 for token in fresh)
    with pytest.raises(ViewerError, match=rf"{TOKEN_ENV} must be 16 or more .* 5 characters"):
        resolve_token(None, environ={TOKEN_ENV: "short"})
    with pytest.raises(ViewerError, match="some of them of other kinds"):
        resolve_token("with spaces and; semicolons", environ={})


def test_a_bad_token_stops_the_viewer_before_it_serves() -> None:
    port = _port()
    context = Context()
    try:
        with pytest.raises(ViewerError, match="16 or more"):
            Viewer(context, ViewerOptions(host="0.0.0.0", port=port, token="tiny"))
    finally:
        context.close()
    with socket.socket() as s:
        s.bind(("0.0.0.0", port))  # nothing was left listening on it


def test_a_server_the_check_cannot_reach_is_stopped_not_served() -> None:
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen()
    with pytest.raises(ViewerError, match="could not be put in front"):
        TokenGate("t" * 16).start(lambda: listener, port_of=lambda s: s.getsockname()[1],
                                  stop=lambda s: s.close())
    assert listener.fileno() == -1
