"""Run `ar4sim` as real processes against a graph in other processes, each module in its own graph.

Every test module gets its own ROS domain and router port, so its background processes never meet
those of another module (or a user's running system).
"""

from __future__ import annotations

import os
import queue
import random
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@dataclass
class Background:
    """A process started by a test, with its stdout read line by line as it comes."""

    proc: subprocess.Popen[str]
    lines: queue.Queue[str] = field(default_factory=queue.Queue)
    seen: list[str] = field(default_factory=list)
    pump: threading.Thread | None = None

    def all_lines(self, timeout_s: float = 10.0) -> list[str]:
        """Return every line printed, once the process has ended and its output is read."""
        self.proc.wait(timeout_s)
        if self.pump is not None:
            self.pump.join(timeout_s)
        while not self.lines.empty():
            self.seen.append(self.lines.get_nowait())
        return self.seen

    def wait_for(self, text: str, timeout_s: float = 20.0) -> str:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=0.1)
            except queue.Empty:
                if self.proc.poll() is not None:
                    break
                continue
            self.seen.append(line)
            if text in line:
                return line
        err = self.proc.stderr.read() if self.proc.poll() is not None and self.proc.stderr else ""
        raise AssertionError(f"{text!r} not printed within {timeout_s} s; got {self.seen!r} {err}")

    def stop(self, sig: int = signal.SIGINT, timeout_s: float = 10.0) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        return self.proc.returncode


class Cli:
    """Start `ar4sim` (and helper scripts) in the module's own graph."""

    def __init__(self) -> None:
        self.env = dict(os.environ)
        # Above the range the test session's own domain is drawn from, on a router of its own.
        self.env["ROS_DOMAIN_ID"] = str(random.randint(201, 232))
        self.env["AR4SIM_ROUTER"] = f"tcp/127.0.0.1:{_free_port()}"
        self.env["PYTHONUNBUFFERED"] = "1"
        self._started: list[Background] = []

    def run(
        self, *args: str, timeout_s: float = 30.0, env: dict[str, str] | None = None
    ) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [sys.executable, "-m", "ar4sim", *args],
            env={**self.env, **(env or {})},
            capture_output=True,
            text=True,
            timeout=timeout_s,
            stdin=subprocess.DEVNULL,
        )

    def run_many(self, *commands: list[str]) -> list[subprocess.CompletedProcess[str]]:
        """Run several `ar4sim` commands at once (they mostly wait on the graph); return each."""
        procs = [
            subprocess.Popen(
                [sys.executable, "-m", "ar4sim", *argv],
                env=self.env,
                stdin=subprocess.DEVNULL,
                stdout=subprocess.PIPE,
                stderr=subprocess.PIPE,
                text=True,
            )
            for argv in commands
        ]
        results = []
        for argv, proc in zip(commands, procs, strict=True):
            out, err = proc.communicate(timeout=60)
            results.append(subprocess.CompletedProcess(argv, proc.returncode, out, err))
        return results

    def start(self, argv: list[str]) -> Background:
        proc = subprocess.Popen(
            argv,
            env=self.env,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        bg = Background(proc)

        def pump() -> None:
            assert proc.stdout is not None
            for line in proc.stdout:
                bg.lines.put(line.rstrip("\n"))

        bg.pump = threading.Thread(target=pump, daemon=True)
        bg.pump.start()
        self._started.append(bg)
        return bg

    def start_cli(self, *args: str) -> Background:
        return self.start([sys.executable, "-m", "ar4sim", *args])

    def start_peer(self) -> Background:
        peer = self.start([sys.executable, str(HERE / "graph_peer.py")])
        peer.wait_for("ready")
        return peer

    def close(self) -> None:
        for bg in reversed(self._started):
            bg.stop()
            for stream in (bg.proc.stdin, bg.proc.stdout, bg.proc.stderr):
                if stream is not None:
                    stream.close()


@pytest.fixture(scope="module")
def cli() -> Iterator[Cli]:
    """Return a runner of `ar4sim` processes in a graph of this module's own."""
    runner = Cli()
    yield runner
    runner.close()


@pytest.fixture(scope="module")
def peer(cli: Cli) -> Background:
    """Return the module's graph peer (service, action server, parameters), started once."""
    return cli.start_peer()


def wait_until(check: Callable[[], bool], timeout_s: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if check():
            return True
        time.sleep(0.1)
    return False
