"""`ar4sim_testing echo`: print its argv and named arguments as JSON, then exit or wait.

With `--exit CODE` among its arguments it returns CODE at once; otherwise it waits for
shutdown. Tests read the printed line to see what a launch handed to a node.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ar4sim.nodes.registry import RunContext


def main(run: RunContext) -> int:
    """Print one JSON line {"argv": […], "named": {…}}; exit with --exit CODE or on shutdown."""
    print("echo " + json.dumps({"argv": run.argv, "named": run.named_args}), flush=True)
    if "--exit" in run.argv:
        return int(run.argv[run.argv.index("--exit") + 1])
    run.ready.set()
    run.shutdown.wait()
    return 0
