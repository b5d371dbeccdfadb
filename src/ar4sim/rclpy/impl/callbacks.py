"""Running a user's callback the rclpy way, from inside the graph's executor.

The graph's executor calls the graph entity's callback; the layer's wrapper hands the user's
callback to the rclpy executor (exceptions raised from `spin_once`, coroutines run as Tasks).
Under an executor of the graph itself, the callback simply runs.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.rclpy.executors import Executor

if TYPE_CHECKING:
    from ar4sim.graph.node import Node as GraphNode


def run_user_callback(
    graph_node: GraphNode,
    callback: Callable[..., Any],
    args: tuple[Any, ...],
    group: CallbackGroup,
    on_done: Callable[[Any], Any] | None = None,
    on_error: Callable[[BaseException], Any] | None = None,
) -> None:
    """Run `callback(*args)` under the node's executor; `on_done(result)` when it finished."""
    executor = graph_node.executor
    if isinstance(executor, Executor):
        executor._run_callback(callback, args, group, on_done, on_error)
        return
    try:
        result = callback(*args)
    except BaseException as exc:
        if on_error is not None:
            on_error(exc)
        raise
    if on_done is not None:
        on_done(result)
