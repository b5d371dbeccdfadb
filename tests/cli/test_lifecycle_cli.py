"""`ar4sim lifecycle nodes|get|set|list` against the lifecycle talker in another process."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

Cli = Any


def wait_until(check: Callable[[], bool], timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if check():
            return True
        time.sleep(0.2)
    return False


def test_lifecycle_verbs_drive_the_talker(cli: Cli) -> None:
    talker = cli.start_cli("run", "lifecycle", "lifecycle_talker", "--ros-args", "-r", "__ns:=/lab")
    assert wait_until(lambda: cli.run("lifecycle", "nodes").stdout == "/lab/lc_talker\n", 20)
    assert cli.run("lifecycle", "get", "/lab/lc_talker").stdout == "unconfigured [1]\n"
    listed = cli.run("lifecycle", "list", "/lab/lc_talker").stdout.splitlines()
    assert listed[:3] == ["- configure [1]", "\tStart: unconfigured", "\tGoal: configuring"]

    done = cli.run("lifecycle", "set", "/lab/lc_talker", "configure")
    assert (done.returncode, done.stdout) == (0, "Transitioning successful\n"), done.stderr
    refused = cli.run("lifecycle", "set", "/lab/lc_talker", "deactivate")
    assert refused.returncode == 1
    assert refused.stdout.splitlines() == [
        "Unknown transition requested, available ones are:",
        "- cleanup [2]",
        "- activate [3]",
        "- shutdown [6]",
    ]
    assert cli.run("lifecycle", "get").stdout == "/lab/lc_talker: inactive [2]\n"
    unknown = cli.run("lifecycle", "get", "/lab/lc_talkr")
    assert unknown.returncode == 1
    assert "'/lab/lc_talkr' is not a managed node here; closest known: /lab/lc_talker" in (
        unknown.stderr
    )
    assert talker.stop() == 0
