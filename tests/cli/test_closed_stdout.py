"""A closed standard output (`| head`) ends any verb quietly with 0 instead of a traceback."""

from __future__ import annotations

import io
import subprocess
import sys
from typing import Any

import pytest

from ar4sim.cli.main import main

Cli = Any


class _ReaderGoneAway(io.StringIO):
    """Standard output whose reader leaves after `keep` writes (a pipe into `head`)."""

    def __init__(self, keep: int) -> None:
        super().__init__()
        self.keep = keep
        self.refused = 0

    def write(self, text: str) -> int:
        if self.keep <= 0:
            self.refused += 1
            raise BrokenPipeError(32, "Broken pipe")
        self.keep -= 1
        return super().write(text)

    def fileno(self) -> int:
        raise io.UnsupportedOperation("no file descriptor")


def test_a_listing_into_a_closed_pipe_stops_at_the_first_refused_write(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    with capsys.disabled():
        stream = _ReaderGoneAway(keep=2)
        monkeypatch.setattr(sys, "stdout", stream)
        code = main(["pkg", "list"])
        monkeypatch.undo()
    assert code == 0
    assert len(stream.getvalue().splitlines()) == 1  # print writes the text, then its newline
    assert stream.refused == 1, "the command went on writing after the reader left"


def test_topic_echo_into_a_pipe_that_closes_exits_quietly(cli: Cli) -> None:
    talker = cli.start_cli(
        "topic", "pub", "/piped", "std_msgs/msg/String", "{data: hi}", "--rate", "20"
    )
    talker.wait_for("publishing #1")
    echo = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "topic", "echo", "/piped", "--flow-style"],
        env=cli.env,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert echo.stdout is not None and echo.stderr is not None
        first = [echo.stdout.readline() for _ in range(4)]
        assert first[0].strip() == "{data: hi}", first
        echo.stdout.close()  # `head -4` has what it wanted and exits
        code = echo.wait(15)
        errors = echo.stderr.read()
    finally:
        if echo.poll() is None:
            echo.kill()
            echo.wait(5)
        talker.stop()
    assert code == 0, errors
    assert "Traceback" not in errors and "BrokenPipe" not in errors, errors
    assert errors == "", errors
