"""Run a command as an OS process, reading its output line by line."""

from __future__ import annotations

import asyncio
import os
from collections.abc import Sequence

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
    ) -> None:
        self.cmd = list(cmd)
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
        if self.shell:
            process = await asyncio.create_subprocess_shell(
                " ".join(self.cmd),
                cwd=self.cwd,
                env=env,
                stdin=asyncio.subprocess.DEVNULL,
                stdout=asyncio.subprocess.PIPE,
                stderr=asyncio.subprocess.PIPE,
                start_new_session=True,
            )
        else:
            process = await asyncio.create_subprocess_exec(
                *self.cmd,
                cwd=self.cwd,
                env=env,
                stdin=asyncio.subprocess.DEVNULL,
                stdout=asyncio.subprocess.PIPE,
                stderr=asyncio.subprocess.PIPE,
                start_new_session=True,
            )
        self._process = process
        self.pid = process.pid
        for fd, stream in ((1, process.stdout), (2, process.stderr)):
            assert stream is not None
            self._readers.append(asyncio.create_task(_read_lines(stream, fd, on_output)))

    async def wait(self) -> int:
        """Return the exit code once the process ended and its output was read."""
        assert self._process is not None
        code = await self._process.wait()
        await asyncio.gather(*self._readers, return_exceptions=True)
        return code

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
