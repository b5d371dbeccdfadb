"""The shipped dual-arm system under load, and after its clients or the world itself are killed.

One launch of `annin_ar4_multi_arm gazebo.launch.py` serves the module. Each client is a process
of its own (tests/system/load_client.py) on the system's graph: 16 of them call both arms'
`list_controllers` and `get_parameters` at 50 Hz and send goal after goal to both trajectory
controllers; some are killed with SIGKILL mid-call; at last the launch itself is killed, and a
long-lived process of the graph must see it go and find it again when it is launched anew.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from .rig import REPO, PrintedLines, System, controller_states, start_system

CLIENT = Path(__file__).with_name("load_client.py")
SHIPPED = ["annin_ar4_multi_arm", "gazebo.launch.py"]
LOAD_CLIENTS = 16
LOAD_SECONDS = 2.0
GOALS_PER_ARM = 3
# A goal preempted by a later one ends ABORTED (as ROS 2's JTC does), a canceled one CANCELED.
CLEAN_ENDS = {"SUCCEEDED", "ABORTED", "CANCELED"}


class ClientProcess:
    """One load_client.py process on the system's graph, its printed lines read in a thread."""

    def __init__(self, system: System, *args: str) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, str(CLIENT), *args], env=system.env, cwd=REPO,
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        )  # fmt: skip
        self.printed = PrintedLines(self.proc, f"load_client.py {' '.join(args)}")

    def go(self) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.write("go\n")
        self.proc.stdin.flush()

    def report(self, timeout_s: float) -> dict[str, Any]:
        """Return the JSON line the client prints last."""
        line = self.printed.wait_for_line("{", timeout_s)
        self.proc.wait(5)
        report: dict[str, Any] = json.loads(line)
        assert "fatal" not in report, self.printed.output()
        return report

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait(5)


def start_clients(system: System, count: int, *args: str) -> list[ClientProcess]:
    """Start `count` clients and let them all go at once, as soon as every one is ready."""
    clients = [ClientProcess(system, *args) for _ in range(count)]
    try:
        for client in clients:
            client.printed.wait_for_line("ready", 30)
        for client in clients:
            client.go()
    except BaseException:
        for client in clients:
            client.kill()
        raise
    return clients


def check(system: System) -> dict[str, Any]:
    """Run the `check` client: one call of each service timed, a goal per arm, active goals."""
    return ClientProcess(system, "check").report(30)


@pytest.fixture(scope="module")
def system() -> Iterator[System]:
    running = start_system(SHIPPED)
    try:
        yield running
    finally:
        running.close()


def test_16_clients_calling_at_50_hz_and_sending_goals_get_every_call_and_goal_ended(
    system: System,
) -> None:
    started = time.monotonic()
    clients = start_clients(system, LOAD_CLIENTS, "load", str(LOAD_SECONDS), str(GOALS_PER_ARM))
    ready_s = time.monotonic() - started
    try:
        reports = [c.report(LOAD_SECONDS + 30) for c in clients]
    finally:
        for client in clients:
            client.kill()
    elapsed = time.monotonic() - started
    summary = json.dumps(reports, indent=None)
    for report in reports:
        # Every call ended: answered, or timed out (or refused) the documented way.
        assert report["errors"] == {}, summary
        assert report["calls_pending"] == 0, summary
        ended = sum(report.get(k, 0) for k in ("answered", "timed_out", "unavailable",
                                               "refused_queue_full"))
        assert report["calls_sent"] == ended > 0, summary
        # Every goal was accepted (each is valid) or refused by a full queue (a refused one is
        # sent again), and every accepted one ended once, cleanly.
        assert report.get("goals_accepted") == 2 * GOALS_PER_ARM, summary
        assert report["goals_sent"] == report["goals_accepted"] + report.get(
            "goals_refused_queue_full", 0), summary
        assert report["goals_without_result"] == 0, summary
        assert report["results_twice"] == 0 and report["results_unknown"] == 0, summary
        assert set(report["statuses"]) <= CLEAN_ENDS, summary
        assert sum(report["statuses"].values()) == report["goals_accepted"], summary
    totals: dict[str, int] = {}
    for report in reports:
        for key, value in report.items():
            if isinstance(value, int):
                totals[key] = totals.get(key, 0) + value
        for name, n in report["statuses"].items():
            totals[name] = totals.get(name, 0) + n
    longest = max(r["elapsed_s"] for r in reports)
    drain = max(r["drain_s"] for r in reports)
    last_result = max(r["last_result_s"] for r in reports)
    samples = {k: v for r in reports for k, v in r["samples"].items()}
    print(f"load of {LOAD_CLIENTS} clients: {elapsed:.1f} s ({ready_s:.1f} s to start them, "
          f"{longest:.1f} s the longest run, {drain:.1f} s the last end after the window, "
          f"{last_result:.1f} s the last goal result): "
          f"{totals}; what the failures said: {samples}")
    assert totals.get("answered", 0) > 0, summary
    # The arms ran all along: both managers answer and every controller is still active.
    for ns in ("/left", "/right"):
        listing = system.cli("control", "list_controllers", "-c", f"{ns}/controller_manager")
        assert set(controller_states(listing.ok().stdout).values()) == {"active"}, listing
    # A bound against a hang, with room for a machine shared with other work.
    assert elapsed < 60, f"the load run took {elapsed:.1f} s"


def test_clients_killed_mid_call_leave_no_stuck_state(system: System) -> None:
    # Long runs with many goals: killed while calls and a goal of each arm are in flight.
    clients = start_clients(system, 6, "load", "60", "1000")
    try:
        for client in clients:
            client.printed.wait_for_line("busy", 20)
        time.sleep(0.3)
        for client in clients:
            client.proc.send_signal(signal.SIGKILL)
    finally:
        for client in clients:
            client.kill()
    assert all(c.proc.returncode == -signal.SIGKILL for c in clients)
    report = check(system)
    summary = json.dumps(report)
    # No callback thread is stuck: every service answers a fresh client within a second.
    for service, took in report["calls_s"].items():
        assert isinstance(took, float) and took < 1.0, (service, summary)
    # A fresh goal is carried out, and no goal of the killed clients is left active.
    for ns, (status, _took) in report["goals"].items():
        assert status == "SUCCEEDED", (ns, summary)
    assert report["active_goals"] == {"/left": 0, "/right": 0}, summary
    assert all(n and n > 0 for n in report["known_goals"].values()), summary


def _watch_until(watcher: ClientProcess, what: str, condition: Any, timeout_s: float) -> dict[
        str, Any]:
    deadline = time.monotonic() + timeout_s
    seen = []
    while time.monotonic() < deadline:
        line = watcher.printed.wait_for_line("{", max(0.1, deadline - time.monotonic()))
        probe: dict[str, Any] = json.loads(line)
        seen.append(probe)
        if condition(probe):
            return probe
    raise AssertionError(f"the watcher never saw {what}; its probes: {seen}")


def test_a_world_killed_with_sigkill_is_seen_gone_and_found_again(system: System) -> None:
    # Runs last: it kills the module's system.
    watcher = ClientProcess(system, "watch")
    restarted: System | None = None
    try:
        _watch_until(watcher, "the left arm",
                     lambda p: p["left_nodes"] > 0 and p["call"].startswith("ok"), 20)
        assert system.proc is not None
        os.killpg(system.proc.pid, signal.SIGKILL)
        system.proc.wait(5)
        # The loss is seen: no /left node left in its graph, and the call fails at once with
        # "no server", rather than hanging until its timeout.
        gone = _watch_until(watcher, "the left arm gone",
                            lambda p: p["left_nodes"] == 0 and "no server" in p["call"], 10)
        assert gone["call"].startswith("ServiceUnavailableError"), gone
        assert gone["call_s"] < 1.0, gone
        # It took the meeting point over, so the next launch finds it there.
        _watch_until(watcher, "the router endpoint held", lambda p: p["holds_router"], 5)
        restarted = System(SHIPPED, system.env)
        restarted.start()
        restarted.wait_until_controllers_active()
        back = _watch_until(watcher, "the left arm back",
                            lambda p: p["left_nodes"] > 0 and p["call"].startswith("ok"), 20)
        assert back["call_s"] < 1.0, back
        assert watcher.proc.poll() is None, watcher.printed.output()
    finally:
        watcher.kill()
        if restarted is not None:
            restarted.close()
