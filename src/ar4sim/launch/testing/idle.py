"""`ar4sim_testing idle`: signal readiness, then wait for shutdown and exit 0."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.nodes.registry import RunContext


def main(run: RunContext) -> int:
    """Wait until the run is asked to stop."""
    run.ready.set()
    run.shutdown.wait()
    return 0
