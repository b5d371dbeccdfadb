"""Matching a Node action by its full node name, for event handlers and targeted events."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


def matches_node_name(node_name: str) -> Callable[[Any], bool]:
    """Return a matcher that is true for a node action whose full name is `node_name`.

    A name without a leading '/' is taken as being in the root namespace ('foo' is '/foo').
    """
    wanted = node_name if node_name.startswith("/") else "/" + node_name

    def matcher(action: Any) -> bool:
        try:
            return bool(getattr(action, "node_name", None) == wanted)
        except RuntimeError:  # a Node not yet executed has no name to match
            return False

    return matcher
