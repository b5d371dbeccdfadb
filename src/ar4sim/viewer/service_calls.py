"""Service calls from the viewer's panels: never waited on, every outcome handed to a callback.

A panel asks and goes on; `done(answer, error)` runs on a graph thread when the answer (or the
failure) comes, with the answer None and `error` saying why on failure. What `done` raises is
logged, since a graph thread would otherwise swallow it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.graph import Node

#: What a callback of a goal or call gets: the answer (None on failure) and why it failed.
Done = Callable[[Any, str], None]
#: How long a panel's call may take before it counts as failed.
CALL_TIMEOUT_S = 5.0


def guarded(node: Node, done: Done, who: str) -> Done:
    """Return `done`, logging (as `who`) what it raises."""

    def call(answer: Any, error: str) -> None:
        try:
            done(answer, error)
        except Exception as exc:  # noqa: BLE001 - said once in the log, the panel goes on
            node.get_logger().error(f"{who}: {type(exc).__name__}: {exc}")

    return call


def call_service(node: Node, client: Any, request: Any, done: Done, who: str,
                 hint: str = "") -> None:
    """Send `request` on `client`; `done(response, "")`, or `done(None, why + hint)`."""
    done = guarded(node, done, who)
    # No readiness check first: under load the graph's view of a live server can lag, and a
    # call to a missing one fails all the same, saying so.
    try:
        future = client.call_async(request, timeout_s=CALL_TIMEOUT_S)
    except Exception as exc:  # noqa: BLE001 - the panel says why; the viewer goes on
        done(None, f"{client.service_name}: {type(exc).__name__}: {exc}")
        return

    def finished(f: Any) -> None:
        error = f.exception()
        if error is not None:
            done(None, f"{client.service_name}: {error}{hint}")
        else:
            done(f.result(), "")

    future.add_done_callback(finished)
