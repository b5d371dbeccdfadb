"""Run a command as an OS process, reading its output line by line."""

from __future__ import annotations

import asyncio
import os
import pty
from collections.abc import Sequence
from typing import Any

from ar4sim.launch.execution.runner import OutputCallback


class OsProcess:
    """An OS process: spawned with its own session, output read from pipes."""

    def __init__(
        self,
        cmd: Sequence[str],
        *,
        cwd: str | None,
        env: dict[str, str] | None,
        shell: bool = False,
        emulate_tty: bool = False,
    ) -> None:
        self.cmd = list(cmd)
        self.emulate_tty = emulate_tty
        self.cwd = cwd
        self.env = env
        self.shell = shell
        self.pid = 0
        self._process: asyncio.subprocess.Process | None = None
        self._readers: list[asyncio.Task[None]] = []

    async def start(self, on_output: OutputCallback) -> None:
        """Spawn the process; raise OSError (e.g. FileNotFoundError) if it cannot be spawned."""
        env = dict(self.env) if self.env is not None else None
        if env is not None:
            # Python children print as they go rather than when their buffer fills.
            env.setdefault("PYTHONUNBUFFERED", "1")
        # With emulate_tty the child's stdout and stderr are terminals (one pty each, so that
        # the two streams stay apart): programs then line-buffer and colour as in a terminal.
        ptys = [pty.openpty(), pty.openpty()] if self.emulate_tty else []
        outputs: list[Any] = [ptys[0][1], ptys[1][1]] if ptys else [asyncio.subprocess.PIPE] * 2
        common: dict[str, Any] = {
            "cwd": self.cwd,
            "env": env,
            # A pipe that stays open, as ROS 2 gives: the process never reads the terminal's
            # input, a read waits rather than ending at EOF, and ProcessStdin events write here.
            "stdin": asyncio.subprocess.PIPE,
            "stdout": outputs[0],
            "stderr": outputs[1],
            "start_new_session": True,
        }
        try:
            if self.shell:
                process = await asyncio.create_subprocess_shell(" ".join(self.cmd), **common)
            else:
                process = await asyncio.create_subprocess_exec(*self.cmd, **common)
        except BaseException:
            for parent, child in ptys:
                os.close(parent)
                os.close(child)
            raise
        self._process = process
        self.pid = process.pid
        if ptys:
            for fd, (parent, child) in zip((1, 2), ptys, strict=True):
                os.close(child)  # the child holds its own copy; EOF comes when it exits
                self._readers.append(asyncio.create_task(_read_pty(parent, fd, on_output)))
            return
        for fd, stream in ((1, process.stdout), (2, process.stderr)):
            assert stream is not None
            self._readers.append(asyncio.create_task(_read_lines(stream, fd, on_output)))

    async def wait(self) -> int:
        """Return the exit code once the process ended and its output was read."""
        assert self._process is not None
        code = await self._process.wait()
        await asyncio.gather(*self._readers, return_exceptions=True)
        return code

    def write_stdin(self, data: bytes) -> bool:
        """Write `data` to the process's stdin; return False if it has gone or closed stdin."""
        process = self._process
        if process is None or process.returncode is not None or process.stdin is None:
            return False
        if process.stdin.is_closing():
            return False
        try:
            process.stdin.write(data)
        except (BrokenPipeError, ConnectionResetError):
            return False
        return True

    def send_signal(self, signum: int) -> bool:
        """Send `signum` to the process (its whole process group); return False if gone."""
        if self._process is None or self._process.returncode is not None:
            return False
        try:
            os.killpg(self._process.pid, signum)
        except ProcessLookupError:
            return False
        except PermissionError:
            self._process.send_signal(signum)
        return True


async def _read_lines(stream: asyncio.StreamReader, fd: int, on_output: OutputCallback) -> None:
    while True:
        try:
            raw = await stream.readline()
        except ValueError:
            # A line longer than the reader's limit: take what is buffered as one line.
            raw = await stream.read(65536)
        if not raw:
            return
        on_output(fd, raw.decode("utf-8", errors="replace").rstrip("\n"))


async def _read_pty(parent: int, fd: int, on_output: OutputCallback) -> None:
    """Read lines from the parent side of a pty until every holder of the child side is gone."""
    loop = asyncio.get_running_loop()
    finished: asyncio.Future[None] = loop.create_future()
    pending = b""

    def emit(raw: bytes) -> None:
        # A terminal turns each newline into CR LF.
        on_output(fd, raw.decode("utf-8", errors="replace").rstrip("\r"))

    def readable() -> None:
        nonlocal pending
        try:
            chunk = os.read(parent, 65536)
        except OSError:  # EIO: the child side has been closed by everyone
            chunk = b""
        if not chunk:
            loop.remove_reader(parent)
            if pending:
                emit(pending)
                pending = b""
            if not finished.done():
                finished.set_result(None)
            return
        *lines, pending = (pending + chunk).split(b"\n")
        for line in lines:
            emit(line)

    loop.add_reader(parent, readable)
    try:
        await finished
    finally:
        loop.remove_reader(parent)
        os.close(parent)
