"""Fixtures of the graph tests: a Context per test, and a second Python process to talk to."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from ar4sim.graph import Context

REPO = Path(__file__).resolve().parents[2]


def until(condition: Callable[[], object], within_s: float) -> bool:
    """Return True once `condition()` holds, polling every 10 ms; False after `within_s`."""
    deadline = time.monotonic() + within_s
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.01)
    return True


@pytest.fixture
def ctx() -> Iterator[Context]:
    context = Context()
    yield context
    context.close()


class Peer:
    """A Python process running a script against the same domain and router."""

    def __init__(self, code: str, env: dict[str, str] | None = None) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, "-c", textwrap.dedent(code)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            env={**os.environ, **(env or {})},
            cwd=REPO,
        )

    def wait_line(self, needle: str, timeout_s: float = 15.0) -> str:
        """Return the first output line containing `needle` (fail on exit or timeout)."""
        import selectors
        import time

        assert self.proc.stdout is not None
        selector = selectors.DefaultSelector()
        selector.register(self.proc.stdout, selectors.EVENT_READ)
        deadline = time.monotonic() + timeout_s
        seen = []
        while time.monotonic() < deadline:
            if selector.select(timeout=max(0.0, deadline - time.monotonic())):
                line = self.proc.stdout.readline()
                if not line:
                    break
                seen.append(line)
                if needle in line:
                    return line.strip()
        raise AssertionError(f"peer never printed {needle!r}; its output:\n{''.join(seen)}")

    def finish(self, timeout_s: float = 15.0) -> str:
        """Wait for the process to exit; return the rest of its output (fail on error)."""
        assert self.proc.stdout is not None
        self.close_stdin()
        try:
            self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            out = self.proc.stdout.read()
            raise AssertionError(f"peer did not exit in {timeout_s} s; output:\n{out}") from None
        out = self.proc.stdout.read()
        assert self.proc.returncode == 0, f"peer failed ({self.proc.returncode}):\n{out}"
        return out

    def close_stdin(self) -> None:
        """Close the process's input (scripts that read it until the end then stop)."""
        if self.proc.stdin is not None and not self.proc.stdin.closed:
            self.proc.stdin.close()

    def kill(self) -> None:
        """Stop the process if it still runs."""
        self.close_stdin()
        try:
            self.proc.wait(timeout=3.0)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        if self.proc.stdout is not None:
            self.proc.stdout.close()


@pytest.fixture
def peer() -> Iterator[type[Peer]]:
    started: list[Peer] = []

    class Tracked(Peer):
        def __init__(self, code: str, env: dict[str, str] | None = None) -> None:
            super().__init__(code, env)
            started.append(self)

    yield Tracked
    for p in started:
        p.kill()
