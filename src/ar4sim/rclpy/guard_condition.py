"""GuardCondition (rclpy's): `trigger()` makes the executor run its callback once."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ar4sim.rclpy.impl.callbacks import run_user_callback

if TYPE_CHECKING:
    from ar4sim.graph.callback_groups import CallbackGroup
    from ar4sim.graph.node import Node as GraphNode


class GuardCondition:
    """A condition that wakes the executor; each trigger runs `callback()` once."""

    def __init__(
        self, graph_node: GraphNode, callback: Callable[[], Any] | None,
        callback_group: CallbackGroup,
    ) -> None:  # fmt: skip
        self.callback = callback
        self.callback_group = callback_group
        self.node = graph_node
        self._triggers = 0
        self._lock = threading.Lock()
        graph_node._track(self)

    def trigger(self) -> None:
        """Wake the executor to run the callback."""
        with self._lock:
            self._triggers += 1
        self.node._notify(self)

    def _take(self) -> Callable[[], Any] | None:
        with self._lock:
            if self._triggers == 0:
                return None
            self._triggers -= 1
        callback = self.callback
        if callback is None:
            return lambda: None
        return lambda: run_user_callback(self.node, callback, (), self.callback_group)

    def _pending(self) -> int:
        return self._triggers

    @property
    def handle(self) -> Any:
        """Raise NotImplementedError: there is no rcl guard condition under this layer."""
        raise NotImplementedError("GuardCondition.handle: there is no rcl guard condition here")

    def destroy(self) -> None:
        """Detach from the node."""
        self.node._forget(self)
