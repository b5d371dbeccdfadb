"""`ar4sim_testing stubborn`: ignore the shutdown request for a long time (3 s)."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.nodes.registry import RunContext

IGNORE_S = 3.0


def main(run: RunContext) -> int:
    """Signal readiness, then sleep without looking at `run.shutdown`."""
    run.ready.set()
    time.sleep(IGNORE_S)
    return 0
