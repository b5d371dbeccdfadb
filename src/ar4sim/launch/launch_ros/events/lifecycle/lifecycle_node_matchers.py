"""`matches_node_name` where it used to live (launch_ros.events.lifecycle), with its warning."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any


def matches_node_name(node_name: str) -> Callable[[Any], bool]:
    """Return a matcher of the node called `node_name` (moved to launch_ros.events)."""
    from ar4sim.launch.launch_ros.events.matchers import matches_node_name as moved

    warnings.warn(
        "'matches_node_name' has been moved into the 'launch.events' module and will be removed "
        "from the 'lifecycle' module in the future",
        stacklevel=2,
    )
    return moved(node_name)
