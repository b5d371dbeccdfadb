"""The launch's own log lines: `[LEVEL] [name]: message` on screen, time-stamped in launch.log."""

from __future__ import annotations

import threading
import time
from typing import TextIO

LEVELS = ("DEBUG", "INFO", "WARNING", "ERROR")
_LEVEL_COLOURS = {"DEBUG": "\033[32m", "INFO": "", "WARNING": "\033[33m", "ERROR": "\033[31m"}
_RESET = "\033[0m"


class LaunchLogger:
    """Writes launch messages to a screen stream and a log file; safe from any thread."""

    def __init__(
        self, screen: TextIO, log_file: TextIO | None, *, colour: bool, screen_level: str = "INFO"
    ) -> None:
        self._screen = screen
        self._file = log_file
        self._colour = colour
        self._min = LEVELS.index(screen_level)
        self._lock = threading.Lock()

    def log(self, level: str, name: str, message: str) -> None:
        """Write `[level] [name]: message` (each line of a multi-line message is prefixed)."""
        lines = message.splitlines() or [""]
        with self._lock:
            if self._file is not None:
                stamp = f"{time.time():.7f}"
                for line in lines:
                    self._file.write(f"{stamp} [{level}] [{name}]: {line}\n")
                self._file.flush()
            if LEVELS.index(level) >= self._min:
                colour = _LEVEL_COLOURS[level] if self._colour else ""
                reset = _RESET if colour else ""
                for line in lines:
                    self._screen.write(f"{colour}[{level}] [{name}]: {line}{reset}\n")
                self._screen.flush()

    def write_output(
        self, prefix: str, text: str, *, screen: bool, log: bool, colour_code: str = ""
    ) -> None:
        """Write one line of a process's output with its `[name-N]` prefix."""
        with self._lock:
            if log and self._file is not None:
                self._file.write(f"{time.time():.7f} [{prefix}] {text}\n")
                self._file.flush()
            if screen:
                shown = f"{colour_code}[{prefix}]{_RESET} " if colour_code else f"[{prefix}] "
                self._screen.write(f"{shown}{text}\n")
                self._screen.flush()

    def write_line(self, text: str, *, screen: bool, log: bool) -> None:
        """Write one already formatted line (a process's own output_format) as it is."""
        with self._lock:
            if log and self._file is not None:
                self._file.write(f"{time.time():.7f} {text}\n")
                self._file.flush()
            if screen:
                self._screen.write(f"{text}\n")
                self._screen.flush()

    def close(self) -> None:
        """Close the log file; later lines go to the screen only."""
        with self._lock:
            log_file, self._file = self._file, None
        if log_file is not None:
            log_file.close()

    def debug(self, message: str) -> None:
        """Log at DEBUG as `launch`."""
        self.log("DEBUG", "launch", message)

    def info(self, message: str) -> None:
        """Log at INFO as `launch`."""
        self.log("INFO", "launch", message)

    def warning(self, message: str) -> None:
        """Log at WARNING as `launch`."""
        self.log("WARNING", "launch", message)

    def error(self, message: str) -> None:
        """Log at ERROR as `launch`."""
        self.log("ERROR", "launch", message)
