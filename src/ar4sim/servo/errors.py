"""The root of every error the servo package raises for a configuration it cannot servo with."""

from __future__ import annotations


class ServoConfigError(ValueError):
    """A servo parameter or description that cannot be used: what, the value, what is valid."""
