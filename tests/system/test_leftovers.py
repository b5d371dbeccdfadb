"""Nothing left behind: the temporary files a launch makes are gone once it ends.

Each launch gets `TMPDIR` pointing into the test's own folder, so the test sees exactly what the
launch wrote there: while it runs, its scratch folder holds the parameters files of its nodes (and
the controllers file the launch file writes with `tempfile`); after Ctrl-C, nothing at all.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from ar4sim.launch.execution.scratch_dir import PREFIX, remove_orphans

from .rig import System, graph_env, seed_fixture


def _files_below(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def _check_scratch_while_running(tmp: Path) -> None:
    folders = [p for p in tmp.iterdir() if p.name.startswith(PREFIX)]
    assert len(folders) == 1, _files_below(tmp)
    names = [p.name for p in folders[0].iterdir()]
    # One parameters file per dict of each robot_state_publisher, and the controllers file
    # each arm's launch writes with `tempfile`, all inside the run's folder, none beside it.
    assert sum(n.startswith("launch_params_") for n in names) >= 2, names
    assert any(n.startswith("tmp") and n.endswith(".yaml") for n in names), names
    assert [p.name for p in tmp.iterdir()] == [folders[0].name], _files_below(tmp)


def _run(args: list[str], tmp: Path, stop_with: int, while_ready: Callable[[], None]) -> System:
    """Launch `args` with TMPDIR in `tmp`, call `while_ready` at its ready line, stop it."""
    system = System(args, graph_env(TMPDIR=str(tmp)))
    system.start()
    try:
        system.wait_for_line("[launch]: ready:", 60)
        while_ready()
    finally:
        system.stop(stop_with)
        system.close()
    return system


SHIPPED = ["annin_ar4_multi_arm", "gazebo.launch.py"]


def test_launches_stopped_with_ctrl_c_leave_no_file(tmp_path: Path) -> None:
    # Twice: the second run meets whatever the first left (AR4SIM_LEFTOVER_RUNS for more).
    for _ in range(int(os.environ.get("AR4SIM_LEFTOVER_RUNS", "2"))):
        system = _run(SHIPPED, tmp_path, signal.SIGINT,
                      lambda: _check_scratch_while_running(tmp_path))
        assert system.proc is not None and system.proc.returncode == 0, system.output()
        assert _files_below(tmp_path) == []


def test_the_upstream_launch_file_leaves_no_file(tmp_path: Path) -> None:
    upstream = seed_fixture("gazebo.launch.py")
    if upstream is None:
        pytest.skip("the seed's fixtures are not beside the repository")
    _run([str(upstream)], tmp_path, signal.SIGTERM, lambda: _check_scratch_while_running(tmp_path))
    assert _files_below(tmp_path) == []


def test_a_killed_launch_is_cleaned_up_by_the_next(tmp_path: Path) -> None:
    # A launch killed with SIGKILL cannot clean up; its folder stays until the next one starts.
    _run(SHIPPED, tmp_path, signal.SIGKILL, lambda: None)
    left = [p.name for p in tmp_path.iterdir()]
    assert len(left) == 1 and left[0].startswith(PREFIX), left

    def orphan_gone() -> None:
        assert left[0] not in [p.name for p in tmp_path.iterdir()]
        _check_scratch_while_running(tmp_path)

    _run(SHIPPED, tmp_path, signal.SIGINT, orphan_gone)
    assert _files_below(tmp_path) == []


def test_orphan_folders_of_live_processes_are_kept(tmp_path: Path) -> None:
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    gone = tmp_path / f"{PREFIX}{int(dead.stdout)}-abc"
    alive = tmp_path / f"{PREFIX}{os.getpid()}-def"
    other = tmp_path / "tmp-of-someone-else"
    for folder in (gone, alive, other):
        folder.mkdir()
        (folder / "launch_params_x.yaml").write_text("{}\n")
    assert remove_orphans(tmp_path) == [gone]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([alive.name, other.name])
