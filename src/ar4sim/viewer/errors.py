"""The root exception of the viewer."""

from __future__ import annotations


class ViewerError(Exception):
    """The viewer cannot do what was asked: a bad option, a robot it cannot draw, no world."""
