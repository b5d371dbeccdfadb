"""Run one node of an executable until its RunContext asks it to stop."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.graph import Node
    from ar4sim.nodes.registry import RunContext

_POLL_S = 0.1
"""How often the loop looks at the shutdown flag between callbacks."""


def spin_until_shutdown(node: Node, run: RunContext) -> int:
    """Spin `node` in a single-threaded executor until `run.shutdown`; destroy it; return 0."""
    from ar4sim.graph import SingleThreadedExecutor

    executor = SingleThreadedExecutor()
    executor.add_node(node)
    ready = getattr(run, "ready", None)
    if ready is not None:
        ready.set()
    try:
        while not run.shutdown.is_set():
            executor.spin_once(_POLL_S)
    finally:
        executor.shutdown()
        node.destroy_node()
    return 0
