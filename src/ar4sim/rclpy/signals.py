"""Signal handlers as rclpy installs them: SIGINT and SIGTERM shut down the contexts.

SIGINT then goes on to the previous handler (Python's raises KeyboardInterrupt in `spin`);
SIGTERM only shuts down, so `spin` raises ExternalShutdownException.
"""

from __future__ import annotations

import signal
import threading
import weakref
from enum import IntEnum
from types import FrameType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.rclpy.context import Context

# rclpy's handlers are process-wide: the contexts they shut down and the handlers they replaced.
_contexts: weakref.WeakSet[Context] = weakref.WeakSet()
_previous: dict[int, Any] = {}
_installed = 0


class SignalHandlerOptions(IntEnum):
    """Which signal handlers `rclpy.init` installs."""

    NO = 0
    SIGINT = 1
    SIGTERM = 2
    ALL = 3


def _track_context(context: Context) -> None:
    _contexts.add(context)


def _shutdown_contexts() -> None:
    for context in list(_contexts):
        context.try_shutdown()


def _on_signal(signum: int, frame: FrameType | None) -> None:
    _shutdown_contexts()
    previous = _previous.get(signum)
    if signum == signal.SIGINT and callable(previous):
        previous(signum, frame)


def install_signal_handlers(options: SignalHandlerOptions = SignalHandlerOptions.ALL) -> None:
    """Install the handlers of `options` (only from the main thread; elsewhere nothing)."""
    global _installed
    if threading.current_thread() is not threading.main_thread():
        return
    for flag, signum in ((SignalHandlerOptions.SIGINT, signal.SIGINT),
                         (SignalHandlerOptions.SIGTERM, signal.SIGTERM)):  # fmt: skip
        if options & flag and not _installed & flag:
            _previous[signum] = signal.signal(signum, _on_signal)
            _installed |= flag


def get_current_signal_handlers_options() -> SignalHandlerOptions:
    """Return which handlers are installed."""
    return SignalHandlerOptions(_installed)


def uninstall_signal_handlers() -> None:
    """Put back the handlers that were replaced."""
    global _installed
    if threading.current_thread() is not threading.main_thread():
        return
    for signum, previous in list(_previous.items()):
        signal.signal(signum, previous)
        del _previous[signum]
    _installed = 0
