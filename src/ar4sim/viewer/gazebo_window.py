"""The Gazebo window stand-in: MuJoCo's own viewer on the running world, where a display exists.

`gz sim` without `-s` opens a window; the world server calls `open_gazebo_window` with whether
`-s` was given. With no display it says so once, through `log`, and the world runs headless.
The window follows the world from an AFTER_STEP hook, at most `refresh_hz` times a second of
wall time, and reopens on the new model when a spawn rebuilds it.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.sim.world import HookHandle, World

NO_DISPLAY = ("no display (DISPLAY and WAYLAND_DISPLAY are unset): the world runs without its "
              "window; see it with `ar4sim run rviz2 rviz2` or `ar4sim snapshot -o world.png`")


def display_available(environ: Mapping[str, str] | None = None) -> bool:
    """Return whether a window can be opened (always on macOS and Windows)."""
    env = os.environ if environ is None else environ
    if not sys.platform.startswith("linux"):
        return True
    return bool(env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"))


class GazeboWindow:
    """MuJoCo's passive viewer following `world`."""

    def __init__(self, world: World, launch: Callable[[Any, Any], Any],
                 refresh_hz: float = 60.0) -> None:
        from ar4sim.sim.world import HookStage

        self.world = world
        self._launch = launch
        self._period_s = 1.0 / refresh_hz
        self._last = 0.0
        self._generation = world.generation
        self.handle, self._thread = _open(launch, world)
        self.hook: HookHandle = world.add_hook(HookStage.AFTER_STEP, self._after_step,
                                               "gazebo window")

    def _after_step(self, world: World) -> None:
        now = time.monotonic()
        if now - self._last < self._period_s:
            return
        self._last = now
        if world.generation != self._generation:
            # The passive viewer holds the old model: open it anew on the rebuilt one.
            _close(self.handle, self._thread)
            self._generation = world.generation
            self.handle, self._thread = _open(self._launch, world)
        if self.handle.is_running():
            self.handle.sync()

    @property
    def is_open(self) -> bool:
        """Return whether the window is still open (the user may have closed it)."""
        return bool(self.handle.is_running())

    def close(self) -> None:
        """Close the window and stop following the world."""
        self.world.remove_hook(self.hook)
        _close(self.handle, self._thread)


def _open(launch: Callable[[Any, Any], Any], world: World) -> tuple[Any, list[threading.Thread]]:
    before = set(threading.enumerate())
    handle = launch(world.model, world.data)
    return handle, [t for t in threading.enumerate() if t not in before]


def _close(handle: Any, threads: list[threading.Thread], timeout_s: float = 5.0) -> None:
    # The viewer's own (daemon) thread ends a moment after `close`: wait for it, so that a new
    # window, or the interpreter's exit, never races the old one's OpenGL teardown.
    handle.close()
    for thread in threads:
        thread.join(timeout=timeout_s)


def open_gazebo_window(world: World, server_only: bool,
                       environ: Mapping[str, str] | None = None,
                       log: Callable[[str], None] | None = None) -> GazeboWindow | None:
    """Open the world's window unless `server_only` (`-s`) or there is no display.

    Return the window, or None when the world runs headless (saying why through `log` where
    that was not asked for).
    """
    if server_only:
        return None
    say = log or (lambda text: print(text, file=sys.stderr, flush=True))
    if not display_available(environ):
        say(NO_DISPLAY)
        return None
    try:
        import mujoco.viewer

        return GazeboWindow(world, lambda m, d: mujoco.viewer.launch_passive(
            m, d, show_left_ui=False, show_right_ui=False))
    except Exception as exc:  # noqa: BLE001 - any GUI failure leaves the world headless
        say(f"cannot open the world's window ({type(exc).__name__}: {exc}); the world runs "
            "without it")
        return None
