"""The one place a launch creates the node graph that its embedded nodes share."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ar4sim.launch.errors import LaunchError

if TYPE_CHECKING:
    from ar4sim.graph import Context


def open_graph_context() -> Context:
    """Return a new graph Context for this process (the domain from ROS_DOMAIN_ID)."""
    try:
        from ar4sim.graph import Context
    except ImportError as exc:
        raise LaunchError(
            f"the node graph is not available (ar4sim.graph.Context: {exc}); embedded nodes need it"
        ) from exc
    return Context(domain_id=None)
