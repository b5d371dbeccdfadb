"""The root exception of robot descriptions and the errors derived from it.

Every error names the file (or "<string>") and, where known, the 1-based line, then says what
was expected and what was found, the way a compiler reports.
"""

from __future__ import annotations


class SourceLocatedError(Exception):
    """An error about a file: `source` (or "<string>") and 1-based `line` (0: unknown).

    Both appear in front of the message the way a compiler prints them; the layers that read
    files (descriptions, worlds) derive their file errors from it.
    """

    def __init__(self, message: str, source: str = "<string>", line: int = 0) -> None:
        self.message = message
        self.source = source
        self.line = line
        where = f"{source}:{line}" if line else source
        super().__init__(f"{where}: {message}")


class DescriptionError(SourceLocatedError):
    """A robot description (xacro, URDF, SRDF, YAML, mesh) that cannot be used."""


class DescriptionFileError(DescriptionError):
    """A file that does not exist or cannot be read."""


class MalformedDescriptionError(DescriptionError):
    """Text that is not well-formed XML or YAML, or an element missing what it must hold."""


class XacroError(DescriptionError):
    """xacro refused a file: an unknown or missing argument, a bad expression, a failed include."""


class InvalidModelError(DescriptionError):
    """A well-formed description that does not describe a usable robot.

    For example a joint without limits, a mimic of a missing joint, a link that is not in the
    tree, or a ros2_control joint that the URDF does not have.
    """


def expected_found(what: str, expected: str, found: str) -> str:
    """Return the message "<what>: expected <expected>, found <found>"."""
    return f"{what}: expected {expected}, found {found}"
