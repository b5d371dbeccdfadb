"""Counting the node names a launch starts, so that a name used twice can be warned about."""

from __future__ import annotations

from collections import defaultdict
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext

_KEY = "unique_ros_node_names"


def add_node_name(context: LaunchContext, node_name: str) -> None:
    """Count one more node named `node_name` (a full name) in this launch."""
    try:
        counts = getattr(context.locals, _KEY)
    except AttributeError:
        # A global, not a scoped local: every scope of the launch shares one tally.
        context.extend_globals({_KEY: defaultdict(int)})
        counts = getattr(context.locals, _KEY)
    counts[node_name] += 1


def get_node_name_count(context: LaunchContext, node_name: str) -> int:
    """Return how many nodes named `node_name` this launch has counted."""
    try:
        counts = getattr(context.locals, _KEY)
    except AttributeError:
        return 0
    return int(counts.get(node_name, 0))
