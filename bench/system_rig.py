"""What the system benches share: a launch and an arm client as child processes, and /clock.

`Launch` runs `ar4sim launch ARGS` (at AR4SIM_RTF=0 unless told otherwise) and tells when it
prints `ready:`; `stop` ends it as Ctrl-C would; `ArmClient` runs `arm_client.py` (arms kept
moving through their actions) and reads its report; `ClockWatch` samples /clock on a graph node
of the bench, and `span` turns samples into simulated and wall seconds; `free_router` gives a
bench a meeting point of its own and `percentiles_us` the p50/p99 of latencies. Not a bench
itself (`make bench` leaves it out).
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from types import TracebackType
from typing import Any

BENCH = Path(__file__).resolve().parent
READY_LINE = "[launch]: ready:"
CLIENT_READY_LINE = "client ready"
CLIENT_REPORT_KEY = "goals_done"
ClockSample = tuple[float, int]
"""(perf_counter s when it arrived, simulated ns)."""


def free_router() -> str:
    """Return a Zenoh endpoint on a free loopback port, for a bench's graph of its own."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


def percentiles_us(latencies_ns: Sequence[int]) -> tuple[float, float]:
    """Return the p50 and p99 of nanosecond latencies, in microseconds."""
    ordered = sorted(latencies_ns)
    p50 = statistics.median(ordered) / 1000
    p99 = ordered[min(len(ordered) - 1, int(0.99 * len(ordered)))] / 1000
    return p50, p99


def stop(proc: subprocess.Popen[Any]) -> None:
    """Stop a launch with Ctrl-C (SIGINT), killing it if it does not end within 10 s."""
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(5)


class LineWatch:
    """Reads a child's text output in a thread, remembering each line and when it came."""

    def __init__(self, proc: subprocess.Popen[str]) -> None:
        self.proc = proc
        self.lines: list[str] = []
        self.times: list[float] = []
        self._ended = False
        self._changed = threading.Condition()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            now = time.perf_counter()
            with self._changed:
                self.lines.append(line)
                self.times.append(now)
                self._changed.notify_all()
        with self._changed:
            self._ended = True
            self._changed.notify_all()

    def wait_for(self, text: str, timeout_s: float) -> tuple[str, float]:
        """Return the first line holding `text` and its perf_counter time; raise if none comes."""
        deadline = time.monotonic() + timeout_s
        seen = 0
        with self._changed:
            while True:
                for i in range(seen, len(self.lines)):
                    if text in self.lines[i]:
                        return self.lines[i], self.times[i]
                seen = len(self.lines)
                left = deadline - time.monotonic()
                # The output's end, not the exit: the last lines may still be in the pipe.
                if left <= 0 or self._ended:
                    raise RuntimeError(f"no {text!r} within {timeout_s:g} s (exit "
                                       f"{self.proc.poll()}):\n" + "".join(self.lines[-40:]))
                self._changed.wait(min(left, 0.2))


class Launch:
    """`ar4sim launch ARGS` as a child, output watched.

    At `real_time_factor` (default "0": as fast as it goes; None: the world file's own), in
    `env` (default: this process's).
    """

    def __init__(self, args: Sequence[str], real_time_factor: str | None = "0",
                 env: Mapping[str, str] | None = None) -> None:
        env = {**(os.environ if env is None else env), "PYTHONUNBUFFERED": "1"}
        if real_time_factor is not None:
            env["AR4SIM_RTF"] = real_time_factor
        self.started_at = time.perf_counter()
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "ar4sim", "launch", *args],
            env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            text=True, start_new_session=True)
        self.output = LineWatch(self.proc)

    def wait_ready(self, timeout_s: float) -> float:
        """Return seconds from the start to the `ready:` line; raise if a setup task failed."""
        line, at = self.output.wait_for(READY_LINE, timeout_s)
        if "failed" in line:
            raise RuntimeError(f"the launch is ready with failures: {line.strip()}")
        return at - self.started_at

    def __enter__(self) -> Launch:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        stop(self.proc)


class ArmClient:
    """`arm_client.py` as a child: every namespace's arm following trajectory goals."""

    def __init__(self, namespaces: Sequence[str], states: Sequence[str], tf: Sequence[str]) -> None:
        command = [sys.executable, str(BENCH / "arm_client.py"), *namespaces]
        for ns in states:
            command += ["--states", ns]
        for ns in tf:
            command += ["--tf", ns]
        self.proc = subprocess.Popen(
            command, env={**os.environ, "PYTHONUNBUFFERED": "1"}, stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE, text=True)
        self.output = LineWatch(self.proc)

    def wait_ready(self, timeout_s: float) -> None:
        """Return once every arm has a goal accepted."""
        self.output.wait_for(CLIENT_READY_LINE, timeout_s)

    def finish(self, timeout_s: float = 30.0) -> dict[str, Any]:
        """Stop the client (SIGINT); return its report, asserting every arm finished a goal."""
        self.proc.send_signal(signal.SIGINT)
        line, _ = self.output.wait_for(CLIENT_REPORT_KEY, timeout_s)
        code = self.proc.wait(timeout_s)
        report: dict[str, Any] = json.loads(line)
        assert code == 0, f"the arm client exited with {code}: {report}"
        idle = [ns for ns, done in report["goals_done"].items() if done == 0]
        assert not idle, f"arms that finished no goal: {idle}"
        silent = [topic for topic, count in report["received"].items() if count == 0]
        assert not silent, f"topics the client received nothing on: {silent}"
        return report

    def __enter__(self) -> ArmClient:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self.proc.poll() is None:
            stop(self.proc)  # SIGINT first: a client stopped early says what it waited for


class ClockWatch:
    """The /clock messages a node of the bench receives, with the wall time each arrived."""

    def __init__(self, node: Any) -> None:
        self.samples: list[ClockSample] = []
        self.latest: ClockSample | None = None
        self._lock = threading.Lock()
        node.create_subscription("rosgraph_msgs/msg/Clock", "/clock", self._on_clock, 10)

    def _on_clock(self, msg: Any) -> None:
        sample = (time.perf_counter(), msg.clock.sec * 1_000_000_000 + msg.clock.nanosec)
        with self._lock:
            self.samples.append(sample)
            self.latest = sample

    def take(self) -> list[ClockSample]:
        """Return the samples since the last call."""
        with self._lock:
            taken, self.samples = self.samples, []
        return taken

    def wait_for_sim_ns(self, sim_ns: int, timeout_s: float) -> None:
        """Return once /clock reached `sim_ns`; raise after `timeout_s` of wall time."""
        deadline = time.monotonic() + timeout_s
        while self.latest is None or self.latest[1] < sim_ns:
            if time.monotonic() > deadline:
                raise RuntimeError(f"/clock did not reach {sim_ns / 1e9:.2f} s within "
                                   f"{timeout_s:g} s (at {self.latest})")
            time.sleep(0.05)


@contextlib.contextmanager
def watched_clock(name: str) -> Iterator[ClockWatch]:
    """Yield a ClockWatch on node `name` of a Context of this process, spun in a thread."""
    from ar4sim.graph import Context, MultiThreadedExecutor, Node

    context = Context()
    executor = MultiThreadedExecutor(num_threads=2)
    try:
        node = Node(context, name)
        clock = ClockWatch(node)
        executor.add_node(node)
        threading.Thread(target=executor.spin, daemon=True).start()
        yield clock
    finally:
        executor.shutdown()
        context.close()


def span(samples: Sequence[ClockSample]) -> tuple[float, float]:
    """Return simulated and wall seconds from the first sample to the last."""
    if len(samples) < 2:
        raise RuntimeError(f"{len(samples)} /clock messages in the window: is the world running?")
    (t0, s0), (t1, s1) = samples[0], samples[-1]
    return (s1 - s0) / 1e9, t1 - t0
