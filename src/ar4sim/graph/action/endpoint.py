"""What an action client and an action server share: their node and the resolved action."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.graph.node import Node


class ActionEndpoint:
    """One end of an action on `node`: its type name, its interface and its resolved name."""

    def __init__(self, node: Node, action_type: Any, action_name: str) -> None:
        from ar4sim.graph.node import _type_name

        node._check_alive()
        self.node = node
        self.action_type = _type_name(action_type)
        self._store = node.context.store
        self._desc = self._store.action(self.action_type)
        self.action_name = node.resolve_topic_name(action_name)
