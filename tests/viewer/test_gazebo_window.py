"""The Gazebo window stand-in: headless without a display, MuJoCo's viewer with one."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ar4sim.sim.world import HookStage, World
from ar4sim.viewer.gazebo_window import NO_DISPLAY, display_available, open_gazebo_window

HERE = Path(__file__).resolve().parent

EMPTY = """<?xml version="1.0"?><sdf version="1.6"><world name="w">
<physics type="ignored"><max_step_size>0.001</max_step_size></physics></world></sdf>"""


def test_server_only_opens_nothing_and_says_nothing() -> None:
    said: list[str] = []
    assert open_gazebo_window(World.from_sdf_text(EMPTY, environ={}), server_only=True,
                              environ={"DISPLAY": ":0"}, log=said.append) is None
    assert said == []


def test_without_a_display_it_says_so_once_and_the_world_runs() -> None:
    world = World.from_sdf_text(EMPTY, environ={})
    said: list[str] = []
    assert not display_available({})
    assert open_gazebo_window(world, server_only=False, environ={}, log=said.append) is None
    assert said == [NO_DISPLAY]
    assert world.hooks(HookStage.AFTER_STEP) == []
    assert world.step(10).ok


def _xvfb() -> str:
    found = shutil.which("Xvfb")
    if found:
        return found
    if os.geteuid() != 0 or not shutil.which("apt-get"):
        pytest.skip("Xvfb is not installed and cannot be installed here: apt-get install xvfb")
    done = subprocess.run(["apt-get", "install", "-y", "-qq", "xvfb"], capture_output=True,
                          text=True, timeout=600,
                          env=dict(os.environ, DEBIAN_FRONTEND="noninteractive"))
    if done.returncode != 0 or not shutil.which("Xvfb"):
        pytest.skip(f"installing Xvfb failed: {done.stderr.strip()[-300:]}")
    return str(shutil.which("Xvfb"))


@pytest.mark.timeout(90)
def test_with_a_display_the_window_follows_the_world_and_its_spawns(tmp_path: Path) -> None:
    xvfb = _xvfb()
    read, write = os.pipe()
    # -displayfd: Xvfb picks a free display and writes its number to `write`.
    server = subprocess.Popen([xvfb, "-displayfd", str(write), "-screen", "0", "1024x768x24",
                               "+extension", "GLX", "+render", "-noreset"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              pass_fds=(write,))
    os.close(write)
    try:
        with os.fdopen(read) as numbers:
            display = ":" + numbers.readline().strip()
        assert display != ":", "Xvfb gave no display number"
        env = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE="1")
        env.pop("MUJOCO_GL", None)
        done = subprocess.run([sys.executable, str(HERE / "window_peer.py")], env=env,
                              capture_output=True, text=True, timeout=30)
    finally:
        server.terminate()
        server.wait(timeout=10)
    assert done.returncode == 0, done.stdout + done.stderr
    lines = done.stdout.splitlines()
    opened = int(lines[0].split("bodies=")[1])
    reopened = int(lines[1].split("bodies=")[1].split()[0])
    assert reopened > opened  # the second arm's bodies are in the window's model
    assert lines[1].endswith("open=True") and lines[2] == "closed"
