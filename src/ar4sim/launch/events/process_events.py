"""The events of a running process or embedded node: started, output, exited."""

from __future__ import annotations

import signal as signal_module
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.launch.event import Event

if TYPE_CHECKING:
    from ar4sim.launch.action import Action


class RunningProcessEvent(Event):
    """Something about one run of an ExecuteProcess (or a Node, embedded or not)."""

    name = "launch.events.process.RunningProcessEvent"

    def __init__(
        self,
        *,
        action: Action,
        name: str,
        cmd: list[str],
        cwd: str | None,
        env: dict[str, str] | None,
        pid: int,
    ) -> None:
        self.action = action
        self.process_name = name
        self.cmd = cmd
        self.cwd = cwd
        self.env = env
        self.pid = pid

    @property
    def execute_process_action(self) -> Action:
        """Return the action the process belongs to (the same as `action`)."""
        return self.action

    def describe(self) -> str:
        """Return `<Event>(name, pid)`."""
        return f"{type(self).__name__}({self.process_name}, pid {self.pid})"


class ProcessStarted(RunningProcessEvent):
    """The process was spawned (an embedded node: its main was entered and it is running)."""

    name = "launch.events.process.ProcessStarted"


class ProcessExited(RunningProcessEvent):
    """The process ended with `returncode` (negative: killed by that signal)."""

    name = "launch.events.process.ProcessExited"

    def __init__(self, *, returncode: int, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.returncode = returncode


class ProcessIO(RunningProcessEvent):
    """`text` (bytes) went through `fd` of the process (0: stdin, 1: stdout, 2: stderr)."""

    name = "launch.events.process.ProcessIO"

    def __init__(self, *, text: bytes, fd: int, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.text = text
        self.fd = fd
        self.from_stdin = fd == 0
        self.from_stdout = fd == 1
        self.from_stderr = fd == 2


class ProcessStdin(ProcessIO):
    """Text to write to the process's stdin."""

    name = "launch.events.process.ProcessStdin"

    def __init__(self, *, text: bytes, **kwargs: Any) -> None:
        super().__init__(text=text, fd=0, **kwargs)


class ProcessStdout(ProcessIO):
    """Text the process wrote to its stdout."""

    name = "launch.events.process.ProcessStdout"

    def __init__(self, *, text: bytes, **kwargs: Any) -> None:
        super().__init__(text=text, fd=1, **kwargs)


class ProcessStderr(ProcessIO):
    """Text the process wrote to its stderr."""

    name = "launch.events.process.ProcessStderr"

    def __init__(self, *, text: bytes, **kwargs: Any) -> None:
        super().__init__(text=text, fd=2, **kwargs)


class ProcessTargetedEvent(Event):
    """An event meant for the processes whose action `process_matcher` accepts."""

    name = "launch.events.process.ProcessTargetedEvent"

    def __init__(self, *, process_matcher: Callable[[Any], bool]) -> None:
        if not callable(process_matcher):
            raise TypeError(
                f"{type(self).__name__}'s process_matcher must be a callable taking the action "
                f"(e.g. matches_name('talker-1')), got {type(process_matcher).__name__}"
            )
        self.process_matcher = process_matcher


class ShutdownProcess(ProcessTargetedEvent):
    """Asks the matching processes to stop, as a launch shutdown would (SIGINT, SIGTERM, …)."""

    name = "launch.events.process.ShutdownProcess"


class SignalProcess(ProcessTargetedEvent):
    """Asks for `signal_number` (a signal, or 'SIGKILL') to go to the matching processes."""

    name = "launch.events.process.SignalProcess"

    def __init__(
        self,
        *,
        signal_number: str | signal_module.Signals,
        process_matcher: Callable[[Any], bool],
    ) -> None:
        super().__init__(process_matcher=process_matcher)
        if not isinstance(signal_number, str | signal_module.Signals):
            raise TypeError(
                "SignalProcess's signal_number must be a signal.Signals or the text 'SIGKILL', "
                f"got {type(signal_number).__name__}"
            )
        self.signal = signal_number

    @property
    def signal_name(self) -> str:
        """Return the signal's name, e.g. 'SIGINT'."""
        return self.signal if isinstance(self.signal, str) else self.signal.name


def matches_pid(pid: int) -> Callable[[Any], bool]:
    """Return a matcher accepting the action whose current process has `pid`."""
    return lambda action: _details(action).get("pid") == pid


def matches_name(name: str) -> Callable[[Any], bool]:
    """Return a matcher accepting the action whose process is named `name` (`talker-1`)."""
    return lambda action: _details(action).get("name") == name


def matches_executable(executable: str) -> Callable[[Any], bool]:
    """Return a matcher accepting actions whose command's first word ends with `executable`."""

    def matcher(action: Any) -> bool:
        cmd = _details(action).get("cmd") or [""]
        return str(cmd[0]).endswith(executable)

    return matcher


def _details(action: Any) -> dict[str, Any]:
    # An action not started yet has no details: it matches nothing.
    details = getattr(action, "process_details", None)
    return details if isinstance(details, dict) else {}
