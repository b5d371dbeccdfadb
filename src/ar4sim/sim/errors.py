"""The root exception of the simulated world and the errors derived from it."""

from __future__ import annotations

from ar4sim.description.errors import SourceLocatedError


class SimError(Exception):
    """Anything the simulated world refuses: a bad world file, a spawn that cannot be done."""


class WorldFileError(SimError, SourceLocatedError):
    """A world or model file that does not parse, or holds a value that cannot be used.

    `source` is the file (or "<string>") and `line` the 1-based line of the offending element
    (0 where unknown); both appear in front of the message the way a compiler prints them.
    """


class SpawnError(SimError):
    """A robot or model could not be added to the running world."""
