"""The errors a launch raises: one root, `LaunchError`, and a few kinds below it."""

from __future__ import annotations

from collections.abc import Sequence


class LaunchError(Exception):
    """Root of every error raised by `ar4sim.launch`."""


class SubstitutionFailure(LaunchError, RuntimeError):
    """A substitution could not be evaluated (missing configuration, failing command, ...).

    Also a RuntimeError, as in ROS 2, so that `except RuntimeError` in a launch file catches it.
    """


class InvalidLaunchArgumentError(LaunchError, RuntimeError):
    """A launch argument is missing, or its value is not one of its choices.

    Also a RuntimeError, as ROS 2 raises for these, so that `except RuntimeError` catches it.
    """


class InvalidConditionExpressionError(LaunchError, ValueError):
    """A condition's expression evaluated to something other than a boolean word.

    Also a ValueError, as in ROS 2, so that `except ValueError` in a launch file catches it.
    """


class InvalidFrontendLaunchFileError(LaunchError):
    """A markup launch file (XML, YAML) has an unknown tag, attribute or a bad value."""


class InvalidLaunchFileError(LaunchError):
    """A launch file could not be loaded (missing, wrong extension, no description function).

    Raised with a message, or, as ROS 2 does when every loader failed, with the file's format
    and the errors the loaders raised: `InvalidLaunchFileError(".py", likely_errors=[...])`
    (with `likely_errors`, the first argument names the format, as `extension=` does).
    """

    def __init__(
        self,
        message: str = "",
        *,
        extension: str | None = None,
        likely_errors: Sequence[BaseException] | None = None,
    ) -> None:
        errors = list(likely_errors or [])
        if errors:
            kind = extension if extension is not None else message
            plural = "multiple exceptions" if len(errors) > 1 else "exception"
            text = f"Caught {plural} when trying to load file of format [{kind}]:"
            text += "".join(f"\n - {type(error).__name__}: {error}" for error in errors)
            self.__cause__ = errors[0]
        elif message:
            text = message
        else:
            text = "The launch file may have a syntax error, or its format is unknown"
        super().__init__(text)
        self.extension = extension if extension is not None else ("" if not errors else message)
        self.likely_errors = errors


class LaunchFileNotFoundError(InvalidLaunchFileError, FileNotFoundError):
    """No file at the launch file's path; also a FileNotFoundError, as ROS 2 raises."""


class NodeResolutionError(LaunchError):
    """A Node's (package, executable) pair is not known, or its named arguments are not accepted."""
