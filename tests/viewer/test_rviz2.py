"""The rviz2 executable: options, errors, and the page it serves when run as ros2 run runs it."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from ar4sim.nodes.catalog import default_registry
from ar4sim.nodes.rviz2.main import Rviz2ArgsError, parse_args
from ar4sim.viewer.app import ViewerOptions
from ar4sim.viewer.errors import ViewerError

REPO = Path(__file__).resolve().parents[2]
# Straight to the page: no proxy from the environment in between.
_DIRECT = urllib.request.build_opener(urllib.request.ProxyHandler({}))


def test_options_and_their_errors() -> None:
    args = parse_args(["-d", "x.rviz", "--port", "9000", "--ros-args", "-r", "__ns:=/a"])
    assert (args.host, args.port, args.display_config) == ("127.0.0.1", 9000, "x.rviz")
    with pytest.raises(Rviz2ArgsError, match="--port: invalid int value"):
        parse_args(["--port", "many"])
    assert parse_args(["-f", "world", "--fullscreen"]).ignored == ["-f", "world", "--fullscreen"]
    with pytest.raises(ViewerError, match="not in 1..65535"):
        ViewerOptions(port=0)
    with pytest.raises(ViewerError, match="updates per second"):
        ViewerOptions(rate_hz=0.0)
    assert ("rviz2", "rviz2") in default_registry()


def _outward_address() -> str | None:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            s.connect(("10.254.254.254", 1))  # no packet is sent: this only picks a route
            address: str = s.getsockname()[0]
        except OSError:
            return None
    return None if address.startswith("127.") else address


def _start(port: int, *extra: str) -> tuple[subprocess.Popen[str], str]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "run", "rviz2", "rviz2", "--port", str(port), *extra],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=REPO,
        env=dict(os.environ),
    )
    assert proc.stdout is not None
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            break
        if "the viewer is at" in line:
            return proc, line.split("the viewer is at", 1)[1].strip()
    proc.terminate()
    raise AssertionError("rviz2 printed no address")


def _stop(proc: subprocess.Popen[str]) -> None:
    proc.terminate()
    proc.wait(timeout=15)
    assert proc.returncode in (0, -15)


@pytest.mark.timeout(60)
def test_ar4sim_run_rviz2_prints_its_loopback_address_and_serves_the_page(
    free_port: int,
) -> None:
    proc, url = _start(free_port)
    try:
        assert url == f"http://127.0.0.1:{free_port}/"
        with _DIRECT.open(url, timeout=10) as reply:
            assert reply.status == 200 and b"<html" in reply.read().lower()
        # Loopback only: this host's other address does not answer.
        outward = _outward_address()
        if outward is not None:
            with pytest.raises(OSError):
                socket.create_connection((outward, free_port), timeout=2).close()
    finally:
        _stop(proc)


@pytest.mark.timeout(60)
def test_host_flag_opens_the_page_wider(free_port: int) -> None:
    outward = _outward_address()
    if outward is None:
        pytest.skip("this host has no address besides loopback to reach the page on")
    proc, url = _start(free_port, "--host", "0.0.0.0")
    try:
        # Beyond loopback the page wants the token the start line printed.
        assert "?token=" in url
        with _DIRECT.open(url.replace("127.0.0.1", outward), timeout=10) as reply:
            assert reply.status == 200
        with pytest.raises(urllib.error.HTTPError) as refused:
            _DIRECT.open(f"http://{outward}:{free_port}/", timeout=10)
        assert refused.value.code == 403
    finally:
        _stop(proc)
