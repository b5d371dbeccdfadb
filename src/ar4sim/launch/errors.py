"""The errors a launch raises: one root, `LaunchError`, and a few kinds below it."""

from __future__ import annotations


class LaunchError(Exception):
    """Root of every error raised by `ar4sim.launch`."""


class SubstitutionFailure(LaunchError):
    """A substitution could not be evaluated (missing configuration, failing command, ...)."""


class InvalidLaunchArgumentError(LaunchError):
    """A launch argument is missing, or its value is not one of its choices."""


class InvalidConditionExpressionError(LaunchError):
    """A condition's expression evaluated to something other than a boolean word."""


class InvalidFrontendLaunchFileError(LaunchError):
    """A markup launch file (XML, YAML) has an unknown tag, attribute or a bad value."""


class InvalidLaunchFileError(LaunchError):
    """A launch file could not be loaded (missing, wrong extension, no description function)."""


class NodeResolutionError(LaunchError):
    """A Node's (package, executable) pair is not known, or its named arguments are not accepted."""
