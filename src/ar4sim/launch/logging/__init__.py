"""`launch.logging`: the Python-logging side of a launch, as ROS 2 launch files see it.

`launch_config` holds the verbosity, the log folder (`$ROS_LOG_DIR`, else `$ROS_HOME/log`, else
`~/.ros/log`, with one unique sub-folder per run and a `latest` link next to it), the screen
handler and the log-file handlers, and their formats (`OVERRIDE_LAUNCH_SCREEN_FORMAT` and
`OVERRIDE_LAUNCH_LOG_FORMAT` win over what code sets). `get_logger(name)` returns a logger that
writes to the screen and to launch.log; `get_output_loggers(process, output)` returns the two
loggers a process's stdout and stderr go through, routed as `output` says.

ar4sim's own launch output (LaunchRuntime's LaunchLogger) does not go through here; this module
serves launch files and tools that use the ROS 2 API.
"""

from __future__ import annotations

import datetime
import logging
import os
import socket
import sys
import warnings
import weakref
from collections.abc import Callable, Mapping
from typing import Any

from ar4sim.launch.logging import handlers

__all__ = ["get_logger", "get_output_loggers", "handlers", "launch_config", "reset"]

SOURCES = ("stdout", "stderr", "both")
DESTINATIONS = ("screen", "log", "own_log")
_ALIASES: dict[str, dict[str, set[str]]] = {
    "screen": {"both": {"screen"}},
    "log": {"both": {"log"}, "stderr": {"screen"}},
    "both": {"both": {"log", "screen"}},
    "own_log": {"both": {"own_log"}, "stdout": {"own_log"}, "stderr": {"own_log"}},
    "full": {"both": {"screen", "log", "own_log"}, "stdout": {"own_log"}, "stderr": {"own_log"}},
}
"""The output= aliases → where each source goes, as ROS 2 defines them."""

_SCREEN_FORMATS = {
    "default": "[{levelname}] [{name}]: {msg}",
    "default_with_timestamp": "{created:.7f} [{levelname}] [{name}]: {msg}",
}
_LOG_FORMATS = {"default": "{created:.7f} [{levelname}] [{name}]: {msg}"}


def _get_logging_directory() -> str:
    """Return `$ROS_LOG_DIR`, else `$ROS_HOME/log`, else `~/.ros/log` (empty counts as unset)."""
    folder = os.environ.get("ROS_LOG_DIR")
    if not folder:
        folder = os.path.join(os.environ.get("ROS_HOME") or os.path.join("~", ".ros"), "log")
    return os.path.normpath(os.path.expanduser(folder))


def _make_unique_log_dir(*, base_path: str) -> str:
    """Create and return `<base_path>/<date-time>-<host>-<pid>`, a folder no run used yet."""
    while True:
        stamp = datetime.datetime.now().strftime("%Y-%m-%d-%H-%M-%S-%f")
        folder = os.path.join(base_path, f"{stamp}-{socket.gethostname()}-{os.getpid()}")
        if not os.path.isdir(folder):
            os.makedirs(folder, exist_ok=True)
            return folder


def _renew_latest_log_dir(*, log_dir: str) -> bool:
    """Point `<parent>/latest` at `log_dir`; return False if `latest` exists and is no link."""
    latest = os.path.join(os.path.dirname(log_dir), "latest")
    if os.path.lexists(latest):
        if not os.path.islink(latest):
            return False
        os.unlink(latest)
    os.symlink(log_dir, latest, target_is_directory=True)
    return True


class _CurrentStdout:
    """Writes to whatever `sys.stdout` is at the time (a test's capture, a redirected stream)."""

    def write(self, text: str) -> int:
        return sys.stdout.write(text)

    def flush(self) -> None:
        sys.stdout.flush()


def _formatter(fmt: str, style: str | None, aliases: Mapping[str, str], what: str) -> Any:
    if fmt in aliases:
        if style is not None:
            raise ValueError(
                f"the '{fmt}' {what} format is an alias with its own style; give no style, or "
                "spell the format out"
            )
        fmt = aliases[fmt]
    if style is None:
        style = "{"
    if style not in ("%", "{", "$"):
        raise ValueError(f"{what} style '{style}' is not valid; valid: %, {{, $")
    return logging.Formatter(fmt, style=style)  # type: ignore[arg-type]


class LaunchConfig:
    """The logging configuration of a launch (see the module docstring)."""

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Forget folder, handlers and formats; verbosity back to INFO."""
        self._log_dir: str | None = None
        self.file_handlers: dict[str, logging.Handler] = {}
        self.screen_handler: logging.Handler | None = None
        self.screen_formatter: logging.Formatter | None = None
        self.file_formatter: logging.Formatter | None = None
        self._log_handler_factory: Callable[..., logging.Handler] | None = None
        logging.root.setLevel(logging.INFO)
        self.set_screen_format("default")
        self.set_log_format("default")

    # -- verbosity ---------------------------------------------------------------------------
    @property
    def level(self) -> int:
        """Return the verbosity every launch logger defaults to."""
        return logging.root.getEffectiveLevel()

    @level.setter
    def level(self, new_level: int | str) -> None:
        logging.root.setLevel(new_level)

    # -- the folder --------------------------------------------------------------------------
    @property
    def log_dir(self) -> str:
        """Return the run's log folder, creating a unique one on first use."""
        if self._log_dir is None:
            self._log_dir = _make_unique_log_dir(base_path=_get_logging_directory())
            try:
                if not _renew_latest_log_dir(log_dir=self._log_dir):
                    warnings.warn("cannot create the 'latest' link to the log folder", stacklevel=2)
            except OSError as exc:
                warnings.warn(
                    f"cannot create the 'latest' link to the log folder: {exc}", stacklevel=2
                )
        return self._log_dir

    @log_dir.setter
    def log_dir(self, new_log_dir: str | None) -> None:
        # None means "work it out again from the environment on next use".
        if new_log_dir is not None:
            if self.file_handlers:
                warnings.warn(
                    f"log files below {self._log_dir} are already in use; they stay there",
                    stacklevel=2,
                )
            if not os.path.isdir(new_log_dir):
                raise ValueError(f"log_dir '{new_log_dir}' is not an existing directory")
        self._log_dir = None if new_log_dir is None else str(new_log_dir)

    # -- handlers ----------------------------------------------------------------------------
    @property
    def log_handler_factory(self) -> Callable[..., logging.Handler]:
        """Return what builds a log file's handler: `factory(path, encoding=...)`."""
        if self._log_handler_factory is None:
            self._log_handler_factory = handlers.WatchedFileHandler
        return self._log_handler_factory

    @log_handler_factory.setter
    def log_handler_factory(self, factory: Callable[..., logging.Handler] | None) -> None:
        self._log_handler_factory = factory

    def set_screen_format(
        self, screen_format: str | None, *, screen_style: str | None = None
    ) -> None:
        """Set the screen format ('default', 'default_with_timestamp', or a logging format)."""
        override = os.environ.get("OVERRIDE_LAUNCH_SCREEN_FORMAT")
        if override:
            screen_format, screen_style = override.encode("latin1").decode("unicode_escape"), "{"
        if screen_format is None:
            self.screen_formatter = None
            return
        self.screen_formatter = _formatter(screen_format, screen_style, _SCREEN_FORMATS, "screen")
        if self.screen_handler is not None:
            self.screen_handler.setFormatter(self.screen_formatter)

    def set_log_format(self, log_format: str | None, *, log_style: str | None = None) -> None:
        """Set the format of launch.log and the other log files ('default' or a format)."""
        override = os.environ.get("OVERRIDE_LAUNCH_LOG_FORMAT")
        if override:
            log_format, log_style = override.encode("latin1").decode("unicode_escape"), "{"
        if log_format is None:
            self.file_formatter = None
            return
        self.file_formatter = _formatter(log_format, log_style, _LOG_FORMATS, "log")
        for handler in self.file_handlers.values():
            handler.setFormatter(self.file_formatter)

    def get_screen_handler(self) -> logging.Handler:
        """Return the one screen handler (it writes to the current sys.stdout)."""
        if self.screen_handler is None:
            self.screen_handler = handlers.StreamHandler(_CurrentStdout())
            self.screen_handler.setFormatter(self.screen_formatter)
        return self.screen_handler

    def get_log_file_path(self, file_name: str = "launch.log") -> str:
        """Return the path of log file `file_name` in the log folder."""
        return os.path.join(self.log_dir, file_name)

    def get_log_file_handler(self, file_name: str = "launch.log") -> logging.Handler:
        """Return the handler of log file `file_name` (the same one on every call)."""
        if file_name not in self.file_handlers:
            handler = self.log_handler_factory(self.get_log_file_path(file_name), encoding="utf-8")
            handler.setFormatter(self.file_formatter)
            self.file_handlers[file_name] = handler
        return self.file_handlers[file_name]


launch_config = LaunchConfig()

_handed_out: weakref.WeakSet[logging.Logger] = weakref.WeakSet()
"""Loggers this module configured: `reset()` takes their handlers and levels back."""


def _own(logger: logging.Logger) -> logging.Logger:
    # Launch loggers print through their own handlers only, not once more through the root's.
    logger.propagate = False
    _handed_out.add(logger)
    return logger


def _add_once(logger: logging.Logger, handler: logging.Handler) -> None:
    if handler not in logger.handlers:
        logger.addHandler(handler)


def log_launch_config(*, logger: logging.Logger = logging.root) -> None:
    """Log where the log files are and the default verbosity."""
    if launch_config.file_handlers:
        logger.info(f"All log files can be found below {launch_config.log_dir}")
    logger.info(f"Default logging verbosity is set to {logging.getLevelName(logging.root.level)}")


def get_logger(name: str | None = None) -> logging.Logger:
    """Return logger `name`, writing to the screen and to launch.log."""
    logger = _own(logging.getLogger(name))
    _add_once(logger, launch_config.get_screen_handler())
    _add_once(logger, launch_config.get_log_file_handler())
    return logger


def _normalize_output(config: str | Mapping[str, Any]) -> dict[str, set[str]]:
    routes: dict[str, set[str]] = {source: set() for source in SOURCES}
    if isinstance(config, str):
        if config not in _ALIASES:
            raise ValueError(
                f"output '{config}' is not valid; valid: {', '.join(_ALIASES)}, or a mapping of "
                f"{', '.join(SOURCES)} to {', '.join(DESTINATIONS)}"
            )
        routes.update({k: set(v) for k, v in _ALIASES[config].items()})
        return routes
    if not isinstance(config, Mapping):
        raise ValueError(f"output {config!r} is not valid; give an alias or a mapping")
    for source, places in config.items():
        if source not in SOURCES:
            raise ValueError(f"output source '{source}' is not valid; valid: {', '.join(SOURCES)}")
        chosen = {places} if isinstance(places, str) else set(places)
        wrong = sorted(str(p) for p in chosen if p not in DESTINATIONS)
        if wrong:
            raise ValueError(
                f"output destination {', '.join(wrong)} for '{source}' is not valid; valid: "
                f"{', '.join(DESTINATIONS)}"
            )
        routes[source] = chosen
    return routes


def get_output_loggers(
    process_name: str, output_config: str | Mapping[str, Any]
) -> tuple[logging.Logger, logging.Logger]:
    """Return the (stdout, stderr) loggers of process `process_name`, routed by `output_config`.

    'screen' prints the bare line; 'log' writes it to launch.log with a time stamp; 'own_log'
    writes it to `<process_name>-<source>.log`, or to `<process_name>.log` for 'both'.
    """
    routes = _normalize_output(output_config)
    for source in ("stdout", "stderr"):
        logger = _own(logging.getLogger(f"{process_name}-{source}"))
        places = routes["both"] | routes[source]
        if "screen" in places:
            screen = launch_config.get_screen_handler()
            if screen not in logger.handlers:
                _set_format_for(screen, logger, "{msg}")
                logger.addHandler(screen)
        if "log" in places:
            main_log = launch_config.get_log_file_handler()
            if main_log not in logger.handlers:
                _set_format_for(main_log, logger, "{created:.7f} {msg}")
                logger.addHandler(main_log)
        if "own_log" in routes[source]:
            own = launch_config.get_log_file_handler(f"{process_name}-{source}.log")
            own.setFormatter(logging.Formatter(fmt=None))
            _add_once(logger, own)
        if "own_log" in routes["both"]:
            combined = launch_config.get_log_file_handler(f"{process_name}.log")
            combined.setFormatter(logging.Formatter("{msg}", style="{"))
            _add_once(logger, combined)
    return logging.getLogger(f"{process_name}-stdout"), logging.getLogger(f"{process_name}-stderr")


def _set_format_for(handler: logging.Handler, logger: logging.Logger, fmt: str) -> None:
    set_for = getattr(handler, "setFormatterFor", None)
    if callable(set_for):
        set_for(logger, logging.Formatter(fmt, style="{"))


def reset() -> None:
    """Take handlers and levels back from every launch logger; reset `launch_config`."""
    for logger in list(_handed_out):
        logger.setLevel(logging.NOTSET)
        del logger.handlers[:]
    launch_config.reset()
