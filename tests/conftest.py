"""Test-wide isolation: no test joins a graph that a user's running ar4sim (or ROS 2) has open.

Every test session gets its own ROS domain and its own router port on loopback, set before any
test imports the graph, and inherited by every process a test starts; the message store's cache
lives in a folder of the tests' own.
"""

from __future__ import annotations

import os
import random
import socket
from pathlib import Path

import pytest


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


os.environ["ROS_DOMAIN_ID"] = str(random.randint(100, 200))
os.environ["AR4SIM_ROUTER"] = f"tcp/127.0.0.1:{_free_port()}"
os.environ.setdefault(
    "AR4SIM_LOG_DIR", str(Path(os.environ.get("TMPDIR", "/tmp")) / "ar4sim-test-log")
)
# The message store's cache: a test session never reads or writes the user's.
os.environ["AR4SIM_CACHE_DIR"] = str(Path(os.environ.get("TMPDIR", "/tmp")) / "ar4sim-test-cache")


@pytest.fixture
def shared_fixtures() -> Path:
    """Return the seed's fixtures folder beside the repository, or skip where it is absent."""
    path = Path(__file__).resolve().parents[1].parent / "shared" / "fixtures"
    if not (path / "gazebo.launch.py").is_file():
        pytest.skip(f"the seed's fixtures are not beside the repository (looked in {path})")
    return path
