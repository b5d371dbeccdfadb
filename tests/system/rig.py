"""A running dual-arm system, started and driven the way a new user does it: by `ar4sim` processes.

One process runs `python -m ar4sim launch …`; every check is another `python -m ar4sim …` process
whose printed text is parsed. Each system gets its own ROS domain and router port on loopback, so
it never meets another test's graph or a user's running system.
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
from collections.abc import Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

REPO = Path(__file__).resolve().parents[2]
SHARED_FIXTURES = REPO / ".." / "shared" / "fixtures"

ARM_JOINTS = [f"joint_{i}" for i in range(1, 7)]
JAWS = ["gripper_jaw1_joint", "gripper_jaw2_joint"]
CONTROLLERS = {
    "joint_state_broadcaster": "joint_state_broadcaster/JointStateBroadcaster",
    "joint_trajectory_controller": "joint_trajectory_controller/JointTrajectoryController",
    "gripper_controller": "position_controllers/GripperActionController",
}
NAMESPACES = ("/left", "/right")

FJT = "control_msgs/action/FollowJointTrajectory"
GRIPPER = "control_msgs/action/GripperCommand"
# The goal of the requirement, word for word as a user types it.
LEFT_GOAL_POSITIONS = [0.5, 0.3, -0.4, 0.2, 0.6, -0.3]
LEFT_GOAL = (
    "{trajectory: {joint_names: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6], "
    "points: [{positions: [0.5, 0.3, -0.4, 0.2, 0.6, -0.3], time_from_start: {sec: 3}}]}}"
)
RIGHT_GRIPPER_GOAL = "{command: {position: 0.014, max_effort: 10.0}}"


def seed_fixture(name: str) -> Path | None:
    """Return the seed's fixture file `name` beside the repository, or None where it is absent."""
    path = (SHARED_FIXTURES / name).resolve()
    return path if path.is_file() else None


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def graph_env(**extra: str) -> dict[str, str]:
    """Return an environment with a graph of its own: a random domain, a free router port."""
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(random.randint(1, 232))
    env["AR4SIM_ROUTER"] = f"tcp/127.0.0.1:{_free_port()}"
    env["PYTHONUNBUFFERED"] = "1"
    env.pop("AR4SIM_RTF", None)
    env.update(extra)
    return env


def session_processes(session_id: int) -> list[str]:
    """Return 'pid command' of every live process in session `session_id` (Linux /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode().strip()
        except OSError:
            continue
        # The command name in field 2 may hold spaces; the fields after its ')' do not.
        fields = stat.rsplit(")", 1)[1].split()
        state, sid = fields[0], int(fields[3])
        if sid == session_id and state != "Z":
            found.append(f"{entry.name} {cmdline}")
    return found


@dataclass
class Result:
    """What one `ar4sim` command printed and how it ended."""

    argv: list[str]
    returncode: int
    stdout: str
    stderr: str

    def ok(self) -> Result:
        """Return self where the command succeeded; fail the test with its output otherwise."""
        assert self.returncode == 0, self.explain()
        return self

    def explain(self) -> str:
        """Return the command and its output, for an assertion message."""
        return (
            f"`ar4sim {' '.join(self.argv)}` exited {self.returncode}\n"
            f"stdout:\n{self.stdout}\nstderr:\n{self.stderr}"
        )

    def first_message(self) -> dict[str, Any]:
        """Return the first message `topic echo` printed, parsed from its YAML."""
        text = self.stdout.split("\n---", 1)[0]
        message = yaml.safe_load(text)
        assert isinstance(message, dict), self.explain()
        return message


class PrintedLines:
    """What a process prints on its stdout (stderr joined to it), line by line, read in a thread."""

    def __init__(self, proc: subprocess.Popen[str], who: str) -> None:
        self.proc = proc
        self.who = who
        self.lines: queue.Queue[str] = queue.Queue()
        self.seen: list[str] = []
        stream = proc.stdout
        assert stream is not None

        def pump() -> None:
            for line in stream:
                self.lines.put(line.rstrip("\n"))

        self._pump = threading.Thread(target=pump, daemon=True)
        self._pump.start()

    def output(self) -> str:
        """Return everything printed so far."""
        while not self.lines.empty():
            self.seen.append(self.lines.get_nowait())
        return "\n".join(self.seen)

    def wait_for_line(self, text: str, timeout_s: float) -> str:
        """Return the first printed line holding `text`; fail if it does not come in time."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=0.1)
            except queue.Empty:
                if self.proc.poll() is not None and self.lines.empty():
                    break
                continue
            self.seen.append(line)
            if text in line:
                return line
        raise AssertionError(
            f"{self.who} did not print {text!r} within {timeout_s} s "
            f"(exit code {self.proc.poll()}); it printed:\n" + self.output()
        )

    def join(self, timeout_s: float = 5.0) -> None:
        """Wait for the reading thread to reach the end of the output."""
        self._pump.join(timeout_s)


@dataclass
class System:
    """One `ar4sim launch` process and the graph it runs on."""

    launch_args: list[str]
    env: dict[str, str]
    proc: subprocess.Popen[str] | None = None
    printed: PrintedLines | None = None

    def start(self) -> None:
        """Start the launch in a session of its own, so every process it makes can be found."""
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "ar4sim", "launch", *self.launch_args],
            env=self.env,
            cwd=REPO,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            start_new_session=True,
        )
        self.printed = PrintedLines(self.proc, "the launch")

    @property
    def seen(self) -> list[str]:
        """Return the lines read so far by `wait_for_line` and `output`."""
        return self.printed.seen if self.printed is not None else []

    def output(self) -> str:
        """Return everything the launch printed so far."""
        return self.printed.output() if self.printed is not None else ""

    def wait_for_line(self, text: str, timeout_s: float) -> str:
        """Return the first printed line holding `text`; fail if it does not come in time."""
        assert self.printed is not None
        return self.printed.wait_for_line(text, timeout_s)

    def wait_until_controllers_active(self, timeout_s: float = 40.0) -> None:
        """Wait until all three controllers are active in both namespaces."""
        self.wait_for_line("ready", timeout_s)
        deadline = time.monotonic() + timeout_s
        while True:
            results = self.cli_many(
                [["control", "list_controllers", "-c", f"{ns}/controller_manager"]
                 for ns in NAMESPACES]
            )
            if all(r.returncode == 0 and controller_states(r.stdout) == dict.fromkeys(
                    CONTROLLERS, "active") for r in results):
                return
            if time.monotonic() > deadline:
                raise AssertionError(
                    "controllers not all active in time:\n"
                    + "\n".join(r.explain() for r in results) + "\nlaunch:\n" + self.output()
                )
            time.sleep(0.3)

    def cli(self, *args: str, timeout_s: float = 30.0) -> Result:
        """Run `python -m ar4sim ARGS` on this system's graph and return what it printed."""
        try:
            done = subprocess.run(
                [sys.executable, "-m", "ar4sim", *args],
                env=self.env,
                cwd=REPO,
                capture_output=True,
                text=True,
                timeout=timeout_s,
                stdin=subprocess.DEVNULL,
            )
        except subprocess.TimeoutExpired as exc:
            raise AssertionError(
                f"`ar4sim {' '.join(args)}` still running after {timeout_s} s; printed:\n"
                f"{exc.stdout!r}\n{exc.stderr!r}"
            ) from None
        return Result(list(args), done.returncode, done.stdout, done.stderr)

    def cli_many(self, commands: Sequence[Sequence[str]], timeout_s: float = 30.0) -> list[Result]:
        """Run several commands at once (they mostly wait on the graph) and return their results."""
        with ThreadPoolExecutor(max_workers=len(commands)) as pool:
            return list(pool.map(lambda argv: self.cli(*argv, timeout_s=timeout_s), commands))

    def echo_once(self, topic: str, *extra: str) -> dict[str, Any]:
        """Return the first message on `topic`, as `ar4sim topic echo --once` prints it."""
        return self.cli("topic", "echo", topic, "--once", *extra).ok().first_message()

    def stop(self, sig: int = signal.SIGINT, timeout_s: float = 10.0) -> float:
        """Send `sig` to the launch and return the seconds until it exited (killed if it hangs)."""
        assert self.proc is not None
        start = time.monotonic()
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout_s)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(5)
        elapsed = time.monotonic() - start
        if self.printed is not None:
            self.printed.join(5)
        return elapsed

    def leftovers(self) -> list[str]:
        """Return the processes of the launch's session that are still alive."""
        assert self.proc is not None
        return session_processes(self.proc.pid)

    def close(self) -> None:
        """Stop the launch and anything it left (a test that stopped it already changes nothing)."""
        if self.proc is None:
            return
        self.stop()
        for line in self.leftovers():
            try:
                os.kill(int(line.split()[0]), signal.SIGKILL)
            except ProcessLookupError:
                pass


def start_system(launch_args: list[str], **env: str) -> System:
    """Start a launch on a graph of its own and wait until every controller is active."""
    system = System(launch_args, graph_env(**env))
    system.start()
    try:
        system.wait_until_controllers_active()
    except BaseException:
        system.close()
        raise
    return system


def controller_states(listing: str) -> dict[str, str]:
    """Return {name: state} from `control list_controllers` output, checking each type."""
    states = {}
    for line in listing.splitlines():
        parts = line.split()
        if len(parts) != 3:
            continue
        name, ctype, state = parts
        assert CONTROLLERS.get(name, ctype) == ctype, f"{name} has type {ctype}: {listing}"
        states[name] = state
    return states


def positions(message: dict[str, Any], names: Iterable[str]) -> list[float]:
    """Return the positions of joints `names` in a JointState message."""
    by_name = dict(zip(message["name"], message["position"], strict=True))
    return [float(by_name[name]) for name in names]


def wait_until(condition: Any, timeout_s: float, what: str) -> Any:
    """Return `condition()` once true; raise AssertionError naming `what` after `timeout_s`."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")
