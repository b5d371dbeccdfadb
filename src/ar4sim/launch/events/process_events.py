"""The events of a running process or embedded node: started, output, exited."""

from __future__ import annotations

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
    """The process wrote `text` (bytes) to `fd` (1: stdout, 2: stderr)."""

    name = "launch.events.process.ProcessIO"

    def __init__(self, *, text: bytes, fd: int, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.text = text
        self.from_stdout = fd == 1
        self.from_stderr = fd == 2
