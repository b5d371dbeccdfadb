"""The process's one SDL event loop, shared by every joy node the process runs.

SDL keeps one event queue per process: two nodes each waiting on it would take each other's
events. So one thread owns SDL: it waits in SDL_WaitEventTimeout (ctypes lets go of the GIL
meanwhile) until the nearest deadline of the readers attached, hands every pad event to each of
them, and runs the work other threads submit (attach, detach, rumble) between two waits, so that
SDL is only ever called from that thread. It ends when the last reader detaches.
"""

from __future__ import annotations

import ctypes
import logging
import math
import queue
import threading
import time
import warnings
from collections.abc import Callable
from types import ModuleType
from typing import Any, NamedTuple, Protocol

from ar4sim.joy.errors import SdlUnavailableError

IDLE_WAIT_S = 0.5
"""The longest single wait: nothing is due, but a stop or a task is noticed this soon anyway."""
DRAIN_MAX = 256
"""Events taken in one go before the readers' deadlines are looked at again."""

_log = logging.getLogger("ar4sim.joy.sdl")


class PadEvent(NamedTuple):
    """One SDL event a reader may care about, copied out of SDL's union."""

    kind: str
    """added (which = device index), removed (which = instance id), joy_axis, joy_button,
    joy_hat (raw Joystick events), pad_axis, pad_button (GameController events)."""
    which: int
    number: int = 0
    """The axis, button or hat, as SDL numbers it."""
    value: int = 0
    """An axis's int16, a button's 1 (down) or 0 (up), a hat's SDL_HAT_* bits."""


class Reader(Protocol):
    """What the loop drives; every method runs on the loop's thread."""

    def start(self, sdl: Any, now_s: float) -> None:
        """Begin: look for the device (SDL's module is `sdl`)."""

    def handle(self, event: PadEvent, now_s: float) -> None:
        """Take one event."""

    def tick(self, now_s: float) -> None:
        """Publish what is due at `now_s`."""

    def deadline_s(self) -> float | None:
        """Return when `tick` next has something to do (None: only on events)."""

    def stop(self) -> None:
        """End: close the device."""


_sdl_module: ModuleType | None = None
_load_lock = threading.Lock()


def load_sdl() -> ModuleType:
    """Return PySDL2's `sdl2` with the joystick and GameController subsystems initialised."""
    global _sdl_module
    with _load_lock:
        if _sdl_module is not None:
            return _sdl_module
        try:
            with warnings.catch_warnings():
                # PySDL2 announces that it found pysdl2-dll's library; that is the normal case.
                warnings.simplefilter("ignore")
                import sdl2
        except (ImportError, RuntimeError) as exc:  # RuntimeError: no SDL2 library found
            raise SdlUnavailableError(
                f"SDL2 cannot be loaded ({exc}); install PySDL2 and pysdl2-dll "
                "(pip install PySDL2 pysdl2-dll), as ar4sim's dependencies list them") from exc
        # Work without a window: no focus is needed for events (a headless box, a background
        # terminal), and SDL must leave SIGINT/SIGTERM to the process, which shuts nodes down.
        sdl2.SDL_SetHint(sdl2.SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, b"1")
        sdl2.SDL_SetHint(sdl2.SDL_HINT_NO_SIGNAL_HANDLERS, b"1")
        if sdl2.SDL_InitSubSystem(sdl2.SDL_INIT_GAMECONTROLLER | sdl2.SDL_INIT_JOYSTICK) != 0:
            raise SdlUnavailableError(
                f"SDL cannot start its joystick subsystem: {sdl_error(sdl2)}")
        _sdl_module = sdl2
        return sdl2


def sdl_error(sdl: Any) -> str:
    """Return SDL's last error message as text."""
    text = sdl.SDL_GetError()
    return text.decode(errors="replace") if text else "no reason given"


def _pad_event(sdl: Any, e: Any) -> PadEvent | None:
    kind = e.type
    if kind == sdl.SDL_JOYDEVICEADDED:
        return PadEvent("added", e.jdevice.which)
    if kind == sdl.SDL_JOYDEVICEREMOVED:
        return PadEvent("removed", e.jdevice.which)
    if kind == sdl.SDL_JOYAXISMOTION:
        return PadEvent("joy_axis", e.jaxis.which, e.jaxis.axis, e.jaxis.value)
    if kind in (sdl.SDL_JOYBUTTONDOWN, sdl.SDL_JOYBUTTONUP):
        return PadEvent("joy_button", e.jbutton.which, e.jbutton.button,
                        int(kind == sdl.SDL_JOYBUTTONDOWN))
    if kind == sdl.SDL_JOYHATMOTION:
        return PadEvent("joy_hat", e.jhat.which, e.jhat.hat, e.jhat.value)
    if kind == sdl.SDL_CONTROLLERAXISMOTION:
        return PadEvent("pad_axis", e.caxis.which, e.caxis.axis, e.caxis.value)
    if kind in (sdl.SDL_CONTROLLERBUTTONDOWN, sdl.SDL_CONTROLLERBUTTONUP):
        return PadEvent("pad_button", e.cbutton.which, e.cbutton.button,
                        int(kind == sdl.SDL_CONTROLLERBUTTONDOWN))
    return None


class SdlLoop:
    """The thread that owns SDL; readers attach to it and detach from it."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._tasks: queue.SimpleQueue[Callable[[], None]] = queue.SimpleQueue()
        self._readers: list[Reader] = []  # touched on the loop's thread only
        self._attached = 0
        self._thread: threading.Thread | None = None
        self._sdl: Any = None
        self._wake_type = 0

    def attach(self, reader: Reader) -> None:
        """Start driving `reader` (loading SDL first; SdlUnavailableError where it cannot)."""
        sdl = load_sdl()

        def add() -> None:
            self._readers.append(reader)
            self._guard(reader.start, sdl, time.monotonic())

        with self._lock:
            if self._sdl is None:
                self._sdl = sdl
                # A private event type: pushing one wakes the wait at once (SDL_PushEvent may
                # be called from any thread).
                self._wake_type = sdl.SDL_RegisterEvents(1)
            self._attached += 1
            self._tasks.put(add)
            if self._thread is None:
                self._thread = threading.Thread(target=self._run, name="SDL joystick events",
                                                daemon=True)
                self._thread.start()
        self._wake()

    def detach(self, reader: Reader, timeout_s: float = 5.0) -> bool:
        """Stop driving `reader` and close its device; return once done (False on timeout)."""
        done = threading.Event()

        def remove() -> None:
            if reader in self._readers:
                self._readers.remove(reader)
                self._guard(reader.stop)
            done.set()

        with self._lock:
            self._attached -= 1
            self._tasks.put(remove)
        self._wake()
        return done.wait(timeout_s)

    def submit(self, task: Callable[[], None]) -> None:
        """Run `task` on the loop's thread soon (dropped when no reader is attached)."""
        with self._lock:
            if self._thread is None:
                return
            self._tasks.put(task)
        self._wake()

    def _wake(self) -> None:
        sdl = self._sdl
        if sdl is None:
            return
        event = sdl.SDL_Event()
        event.type = self._wake_type
        sdl.SDL_PushEvent(ctypes.byref(event))

    def _guard(self, call: Callable[..., None], *args: Any) -> None:
        # One reader's bug must not stop the pads of every other node in the process.
        try:
            call(*args)
        except Exception:
            _log.exception("joystick reader failed; it goes on with the next event")

    def _run_tasks(self) -> None:
        while True:
            try:
                task = self._tasks.get_nowait()
            except queue.Empty:
                return
            self._guard(task)

    def _wait_ms(self, now_s: float) -> int:
        wait_s = IDLE_WAIT_S
        for reader in self._readers:
            due = reader.deadline_s()
            if due is not None:
                wait_s = min(wait_s, due - now_s)
        return max(0, math.ceil(wait_s * 1000.0))

    def _run(self) -> None:
        sdl = self._sdl
        event = sdl.SDL_Event()
        while True:
            self._run_tasks()
            with self._lock:
                if self._attached == 0 and self._tasks.empty():
                    self._thread = None
                    return
            got = sdl.SDL_WaitEventTimeout(ctypes.byref(event), self._wait_ms(time.monotonic()))
            now_s = time.monotonic()
            taken = 0
            while got:
                pad = _pad_event(sdl, event)
                if pad is not None:
                    for reader in list(self._readers):
                        self._guard(reader.handle, pad, now_s)
                taken += 1
                if taken >= DRAIN_MAX:
                    break
                got = sdl.SDL_PollEvent(ctypes.byref(event))
            now_s = time.monotonic()
            for reader in list(self._readers):
                self._guard(reader.tick, now_s)


_shared: SdlLoop | None = None
_shared_lock = threading.Lock()


def shared_loop() -> SdlLoop:
    """Return the process's SDL loop (SDL's queue is per process, so its loop is too)."""
    global _shared
    with _shared_lock:
        if _shared is None:
            _shared = SdlLoop()
        return _shared
