"""`launch.logging.handlers`: the `logging` handlers, each able to format per logger.

A launch shares one screen handler and one launch.log handler between its own loggers and the
process output loggers; the latter must print bare lines while the former print
`[LEVEL] [name]: message`. `setFormatterFor(logger, formatter)` gives one logger its own format
on a shared handler. Every handler class of `logging` and `logging.handlers` is available here
under its own name with that ability.
"""

from __future__ import annotations

import logging
import logging.handlers
from typing import Any


class PerLoggerFormatting:
    """Mixin for a logging.Handler: a formatter per logger name, else the handler's own."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._formatters: dict[str, logging.Formatter] = {}

    def setFormatterFor(  # noqa: N802 - the name ROS 2 gives it
        self, logger: logging.Logger | str, formatter: logging.Formatter
    ) -> None:
        """Format records of `logger` (an instance or a name) with `formatter`."""
        self._formatters[logger if isinstance(logger, str) else logger.name] = formatter

    def unsetFormatterFor(self, logger: logging.Logger | str) -> None:  # noqa: N802
        """Go back to the handler's own formatter for `logger`."""
        self._formatters.pop(logger if isinstance(logger, str) else logger.name, None)

    def format(self, record: logging.LogRecord) -> str:
        """Format `record` with its logger's formatter if one was set."""
        formatter = self._formatters.get(record.name)
        if formatter is not None:
            return formatter.format(record)
        return super().format(record)  # type: ignore[misc]


def with_per_logger_formatting(cls: type[logging.Handler]) -> type[logging.Handler]:
    """Return a subclass of handler class `cls` with per logger formatting, named as `cls`."""
    made = type(cls.__name__, (PerLoggerFormatting, cls), {"__doc__": cls.__doc__})
    return made


class Handler(PerLoggerFormatting, logging.Handler):
    """logging.Handler with per logger formatting."""


class StreamHandler(PerLoggerFormatting, logging.StreamHandler):  # type: ignore[type-arg]
    """logging.StreamHandler with per logger formatting."""


class FileHandler(PerLoggerFormatting, logging.FileHandler):
    """logging.FileHandler with per logger formatting."""


class NullHandler(PerLoggerFormatting, logging.NullHandler):
    """logging.NullHandler with per logger formatting."""


class WatchedFileHandler(PerLoggerFormatting, logging.handlers.WatchedFileHandler):
    """logging.handlers.WatchedFileHandler with per logger formatting."""


class RotatingFileHandler(PerLoggerFormatting, logging.handlers.RotatingFileHandler):
    """logging.handlers.RotatingFileHandler with per logger formatting."""


class TimedRotatingFileHandler(PerLoggerFormatting, logging.handlers.TimedRotatingFileHandler):
    """logging.handlers.TimedRotatingFileHandler with per logger formatting."""


_made: dict[str, type[logging.Handler]] = {}


def __getattr__(name: str) -> Any:
    # Any other handler class of `logging` or `logging.handlers`, built on first use.
    if name in _made:
        return _made[name]
    for module in (logging, logging.handlers):
        candidate = getattr(module, name, None)
        if isinstance(candidate, type) and issubclass(candidate, logging.Handler):
            _made[name] = with_per_logger_formatting(candidate)
            return _made[name]
    raise AttributeError(f"module 'launch.logging.handlers' has no handler named '{name}'")
