"""Process output on screen: `[name-N]` prefixes, coloured only on a terminal."""

import io
import sys
from pathlib import Path

from ar4sim.launch.actions import ExecuteProcess
from ar4sim.launch.launch_description import LaunchDescription
from ar4sim.launch.launch_service import LaunchService


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def run_on(screen: io.StringIO, tmp_path: Path) -> str:
    service = LaunchService(screen=screen, log_dir=tmp_path)
    service.include_launch_description(
        LaunchDescription(
            [ExecuteProcess(cmd=[sys.executable, "-c", "print('hi')"], name="p", output="both")]
        )
    )
    assert service.run() == 0
    return screen.getvalue()


def test_prefix_is_coloured_on_a_terminal_only(tmp_path: Path) -> None:
    plain = run_on(io.StringIO(), tmp_path / "a")
    assert "[p-1] hi" in plain and "\033[" not in plain
    coloured = run_on(Terminal(), tmp_path / "b")
    assert "[p-1]\033[0m hi" in coloured and "\033[3" in coloured
    log = (tmp_path / "b" / "launch.log").read_text()
    assert "[p-1] hi" in log and "\033[" not in log
