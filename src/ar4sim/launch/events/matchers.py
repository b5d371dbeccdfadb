"""Matchers on an event's action, for ProcessTargetedEvent and the action event handlers."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


def matches_action(target_action: Any) -> Callable[[Any], bool]:
    """Return a matcher accepting exactly `target_action` (the same object)."""
    return lambda action: action is target_action
