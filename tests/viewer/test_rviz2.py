"""The rviz2 executable: options, errors, and the page it serves when run as ros2 run runs it."""

from __future__ import annotations

import os
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from ar4sim.nodes.catalog import default_registry
from ar4sim.nodes.rviz2.main import Rviz2ArgsError, parse_args
from ar4sim.viewer.app import ViewerOptions
from ar4sim.viewer.errors import ViewerError

REPO = Path(__file__).resolve().parents[2]


def test_options_and_their_errors() -> None:
    args = parse_args(["-d", "x.rviz", "--port", "9000", "--ros-args", "-r", "__ns:=/a"])
    assert (args.host, args.port, args.display_config) == ("127.0.0.1", 9000, "x.rviz")
    with pytest.raises(Rviz2ArgsError, match="--port: invalid int value"):
        parse_args(["--port", "many"])
    with pytest.raises(ViewerError, match="not in 1..65535"):
        ViewerOptions(port=0)
    with pytest.raises(ViewerError, match="updates per second"):
        ViewerOptions(rate_hz=0.0)
    assert ("rviz2", "rviz2") in default_registry()


@pytest.mark.timeout(60)
def test_ar4sim_run_rviz2_prints_its_loopback_address_and_serves_the_page(
    free_port: int,
) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "run", "rviz2", "rviz2", "--port", str(free_port)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=REPO,
        env=dict(os.environ),
    )
    try:
        assert proc.stdout is not None
        url = ""
        deadline = time.monotonic() + 30
        while not url and time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            if "the viewer is at" in line:
                url = line.split("the viewer is at", 1)[1].strip()
        assert url == f"http://127.0.0.1:{free_port}/"
        with urllib.request.urlopen(url, timeout=10) as reply:
            assert reply.status == 200 and b"<html" in reply.read().lower()
    finally:
        proc.terminate()
        proc.wait(timeout=15)
    assert proc.returncode in (0, -15)
