"""The graph as every process sees it: nodes and endpoints from rmw_zenoh liveliness tokens.

`Context.graph` keeps the tokens of its domain (this process, other processes, real ROS 2 nodes
with rmw_zenoh) and answers `ros2 node/topic/service/action list|info` questions; `wait_for`
blocks until a condition on the graph holds or a timeout passes.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from ar4sim.graph.liveliness import PREFIX, EntityKind, EntityToken
from ar4sim.graph.qos import QoSProfile

_ACTION_INFIX = "/_action/"
_ACTION_SUFFIX = "/_action/feedback"
_FEEDBACK_TYPE_SUFFIX = "_FeedbackMessage"
_QUERY_TIMEOUT_S = 1.0
_QUERY_REPLY_CAPACITY = 1 << 16
"""Liveliness replies a joining process can take in: tokens of the whole domain, with room."""
_SETTLE_S = 0.2
"""Longest a joining Context waits for its direct links before reading the graph."""
_QUIET_S = 0.03
"""A link set unchanged this long counts as settled."""


@dataclass(frozen=True)
class Endpoint:
    """A publisher, subscription, service server or client of one node."""

    node: str
    kind: EntityKind
    name: str
    type_name: str
    type_hash: str
    qos: QoSProfile | None
    zid: str


@dataclass
class NodeInfo:
    """What `ros2 node info` shows for one node."""

    name: str
    namespace: str
    zid: str
    publishers: list[Endpoint] = field(default_factory=list)
    subscriptions: list[Endpoint] = field(default_factory=list)
    services: list[Endpoint] = field(default_factory=list)
    clients: list[Endpoint] = field(default_factory=list)

    @property
    def fully_qualified_name(self) -> str:
        """Return e.g. `/left/controller_manager`."""
        return f"{self.namespace.rstrip('/')}/{self.name}"


def _endpoint(token: EntityToken) -> Endpoint:
    return Endpoint(
        node=token.node_fqn,
        kind=token.kind,
        name=token.topic,
        type_name=token.type_name,
        type_hash=token.type_hash,
        qos=token.qos,
        zid=token.zid,
    )


_WatchKey = tuple[EntityKind, str]
"""What a waiter watches: an entity kind and its name (a node's fully qualified name)."""


def _watch_key(token: EntityToken) -> _WatchKey:
    return (token.kind, token.node_fqn if token.kind == EntityKind.NODE else token.topic)


class GraphView:
    """Live picture of one domain, fed by a liveliness subscriber (thread-safe).

    Entries are indexed by kind and name, so a lookup by name costs the same in a graph of
    thousands of entries as in one of ten. The lock guards the indexes only: waiters run their
    conditions without it, and a new entry wakes only the waiters watching its kind and name
    (and those that watch everything), so the thread delivering entries never queues behind them.
    """

    def __init__(self, domain_id: int) -> None:
        self.domain_id = domain_id
        self._lock = threading.Lock()
        self._tokens: dict[str, EntityToken] = {}
        self._by_kind: dict[EntityKind, dict[str, Endpoint]] = {kind: {} for kind in EntityKind}
        self._by_name: dict[_WatchKey, dict[str, Endpoint]] = {}
        self._waiters: dict[_WatchKey | None, set[threading.Event]] = {}
        self._listeners: tuple[Callable[[EntityToken, bool], None], ...] = ()
        self._subscriber: Any = None
        self.malformed_tokens = 0

    @property
    def key_expr(self) -> str:
        """Return the liveliness key this view watches."""
        return f"{PREFIX}/{self.domain_id}/**"

    def start(self, session: Any, joined: bool = False) -> None:
        """Watch the domain's tokens, and read the present ones before returning (as rmw does).

        A process that `joined` another's router endpoint first waits for the direct links that
        gossip brings (tokens of the other processes come over them), at most `_SETTLE_S`.
        """
        self._subscriber = session.liveliness().declare_subscriber(
            self.key_expr, self._on_sample, history=True
        )
        # The subscriber's history arrives asynchronously; a query returns once all have
        # answered, so the graph is complete when the Context is.
        self._read_present(session)
        if joined and self._settle_links(session):
            self._read_present(session)

    def _read_present(self, session: Any) -> None:
        import zenoh

        # Zenoh's default reply channel holds 256 replies and a joining process blocked on a
        # domain with more tokens (four arms have about 320): a channel room for every token.
        handler: Any = zenoh.handlers.FifoChannel(_QUERY_REPLY_CAPACITY)
        replies = session.liveliness().get(self.key_expr, handler, timeout=_QUERY_TIMEOUT_S)
        for reply in replies:
            if reply.ok is not None:
                self._on_sample(reply.ok)

    @staticmethod
    def _settle_links(session: Any) -> bool:
        """Wait until no new peer link appeared for a while; return whether any did."""
        seen = {str(z) for z in session.info.peers_zid()}
        changed = False
        start = quiet_since = time.monotonic()
        while time.monotonic() - start < _SETTLE_S and time.monotonic() - quiet_since < _QUIET_S:
            time.sleep(0.005)
            current = {str(z) for z in session.info.peers_zid()}
            if current - seen:
                seen |= current
                changed = True
                quiet_since = time.monotonic()
        return changed

    def stop(self) -> None:
        """Stop watching."""
        if self._subscriber is not None:
            self._subscriber.undeclare()
            self._subscriber = None

    def add_listener(self, listener: Callable[[EntityToken, bool], None]) -> None:
        """Call `listener(token, alive)` for each token that appears or disappears."""
        self._listeners = (*self._listeners, listener)

    def _on_sample(self, sample: Any) -> None:
        import zenoh

        key = str(sample.key_expr)
        alive = sample.kind == zenoh.SampleKind.PUT
        token = EntityToken.parse(key)
        if token is None:
            self.malformed_tokens += 1
            return
        self._apply(key, token, alive)

    def add_local(self, token: EntityToken) -> None:
        """Enter a token this process has just declared, before Zenoh reports it back.

        An entity of this process is then in the graph as soon as it exists (a service is
        listed the moment it is created), as the process's own discovery would have it. The
        report that follows changes nothing; the removal still comes from Zenoh, so that a
        token undeclared leaves the graph in the order Zenoh delivers it.
        """
        self._apply(token.key(), token, True)

    def _apply(self, key: str, token: EntityToken, alive: bool) -> None:
        watch = _watch_key(token)
        with self._lock:
            if alive:
                self._tokens[key] = token
                endpoint = _endpoint(token)
                self._by_kind[token.kind][key] = endpoint
                self._by_name.setdefault(watch, {})[key] = endpoint
            else:
                self._tokens.pop(key, None)
                self._by_kind[token.kind].pop(key, None)
                named = self._by_name.get(watch)
                if named is not None:
                    named.pop(key, None)
                    if not named:
                        del self._by_name[watch]
            woken = [*self._waiters.get(watch, ()), *self._waiters.get(None, ())]
        for event in woken:
            event.set()
        for listener in self._listeners:
            try:
                listener(token, alive)
            except Exception:  # a listener's bug must not stop discovery
                import logging

                logging.getLogger("ar4sim.graph").exception("graph listener raised")

    # -- queries ---------------------------------------------------------------------------------

    def tokens(self) -> list[EntityToken]:
        """Return every live token."""
        with self._lock:
            return list(self._tokens.values())

    def nodes(self) -> list[NodeInfo]:
        """Return every node with its endpoints, sorted by fully qualified name."""
        nodes: dict[tuple[str, int], NodeInfo] = {}
        tokens = self.tokens()
        for token in tokens:
            key = (token.zid, token.node_id)
            if key not in nodes:
                nodes[key] = NodeInfo(token.node_name, token.namespace, token.zid)
        for token in tokens:
            info = nodes[(token.zid, token.node_id)]
            bucket = {
                EntityKind.PUBLISHER: info.publishers,
                EntityKind.SUBSCRIPTION: info.subscriptions,
                EntityKind.SERVICE: info.services,
                EntityKind.CLIENT: info.clients,
            }.get(token.kind)
            if bucket is not None:
                bucket.append(_endpoint(token))
        return sorted(nodes.values(), key=lambda n: (n.fully_qualified_name, n.zid))

    def node_names(self) -> list[str]:
        """Return the fully qualified names of the nodes (a name used twice appears twice)."""
        return [n.fully_qualified_name for n in self.nodes()]

    def node(self, fq_name: str) -> NodeInfo | None:
        """Return the node called `fq_name`, if it is in the graph."""
        for info in self.nodes():
            if info.fully_qualified_name == fq_name:
                return info
        return None

    def _endpoints(self, kinds: tuple[EntityKind, ...]) -> list[Endpoint]:
        with self._lock:
            return [e for kind in kinds for e in self._by_kind[kind].values()]

    def _names_and_types(
        self, kinds: tuple[EntityKind, ...], include_hidden_actions: bool
    ) -> dict[str, list[str]]:
        result: dict[str, set[str]] = {}
        for endpoint in self._endpoints(kinds):
            if not include_hidden_actions and _ACTION_INFIX in endpoint.name:
                continue
            result.setdefault(endpoint.name, set()).add(endpoint.type_name)
        return {name: sorted(types) for name, types in sorted(result.items())}

    def topics(self, include_actions: bool = False) -> dict[str, list[str]]:
        """Return topic name → type names (action topics only if asked)."""
        return self._names_and_types(
            (EntityKind.PUBLISHER, EntityKind.SUBSCRIPTION), include_actions
        )

    def services(self, include_actions: bool = False) -> dict[str, list[str]]:
        """Return service name → type names (action services only if asked)."""
        return self._names_and_types((EntityKind.SERVICE, EntityKind.CLIENT), include_actions)

    def actions(self) -> dict[str, list[str]]:
        """Return action name → action type names, found by their feedback topics."""
        result: dict[str, set[str]] = {}
        for endpoint in self._endpoints((EntityKind.PUBLISHER, EntityKind.SUBSCRIPTION)):
            if endpoint.name.endswith(_ACTION_SUFFIX) and endpoint.type_name.endswith(
                _FEEDBACK_TYPE_SUFFIX
            ):
                action = endpoint.name[: -len(_ACTION_SUFFIX)]
                result.setdefault(action, set()).add(
                    endpoint.type_name[: -len(_FEEDBACK_TYPE_SUFFIX)]
                )
        return {name: sorted(types) for name, types in sorted(result.items())}

    def _filtered(self, kind: EntityKind, name: str, type_name: str | None) -> list[Endpoint]:
        with self._lock:
            named = self._by_name.get((kind, name))
            if named is None:
                return []
            return [e for e in named.values() if type_name is None or e.type_name == type_name]

    def publishers(self, topic: str, type_name: str | None = None) -> list[Endpoint]:
        """Return the publishers of `topic` (of `type_name` when given)."""
        return self._filtered(EntityKind.PUBLISHER, topic, type_name)

    def subscriptions(self, topic: str, type_name: str | None = None) -> list[Endpoint]:
        """Return the subscriptions of `topic` (of `type_name` when given)."""
        return self._filtered(EntityKind.SUBSCRIPTION, topic, type_name)

    def service_servers(self, service: str, type_name: str | None = None) -> list[Endpoint]:
        """Return the servers of `service` (of `type_name` when given)."""
        return self._filtered(EntityKind.SERVICE, service, type_name)

    def service_clients(self, service: str, type_name: str | None = None) -> list[Endpoint]:
        """Return the clients of `service` (of `type_name` when given)."""
        return self._filtered(EntityKind.CLIENT, service, type_name)

    def action_servers(self, action: str) -> list[str]:
        """Return the nodes serving `action` (feedback publishers)."""
        return sorted({e.node for e in self.publishers(action + _ACTION_SUFFIX)})

    def action_clients(self, action: str) -> list[str]:
        """Return the nodes that are clients of `action` (feedback subscribers)."""
        return sorted({e.node for e in self.subscriptions(action + _ACTION_SUFFIX)})

    # -- rclpy's names-and-types queries (every name, hidden ones included) ----------------------

    def node_names_and_namespaces(self) -> list[tuple[str, str]]:
        """Return (name, namespace) of every node, as rclpy's `get_node_names_and_namespaces`."""
        return [(n.name, n.namespace) for n in self.nodes()]

    def topic_names_and_types(self) -> list[tuple[str, list[str]]]:
        """Return (topic, types) of every topic, action topics included."""
        return list(self.topics(include_actions=True).items())

    def service_names_and_types(self) -> list[tuple[str, list[str]]]:
        """Return (service, types) of every service, action services included."""
        return list(self.services(include_actions=True).items())

    def action_names_and_types(self) -> list[tuple[str, list[str]]]:
        """Return (action, types) of every action."""
        return list(self.actions().items())

    def _by_node(
        self, kind: EntityKind, node_name: str, namespace: str
    ) -> list[tuple[str, list[str]]]:
        fqn = f"{namespace.rstrip('/')}/{node_name}"
        result: dict[str, set[str]] = {}
        for endpoint in self._endpoints((kind,)):
            if endpoint.node == fqn:
                result.setdefault(endpoint.name, set()).add(endpoint.type_name)
        return [(name, sorted(types)) for name, types in sorted(result.items())]

    def publisher_names_and_types_by_node(
        self, node_name: str, namespace: str
    ) -> list[tuple[str, list[str]]]:
        """Return (topic, types) the node publishes."""
        return self._by_node(EntityKind.PUBLISHER, node_name, namespace)

    def subscriber_names_and_types_by_node(
        self, node_name: str, namespace: str
    ) -> list[tuple[str, list[str]]]:
        """Return (topic, types) the node subscribes to."""
        return self._by_node(EntityKind.SUBSCRIPTION, node_name, namespace)

    def service_names_and_types_by_node(
        self, node_name: str, namespace: str
    ) -> list[tuple[str, list[str]]]:
        """Return (service, types) the node serves."""
        return self._by_node(EntityKind.SERVICE, node_name, namespace)

    def client_names_and_types_by_node(
        self, node_name: str, namespace: str
    ) -> list[tuple[str, list[str]]]:
        """Return (service, types) the node is a client of."""
        return self._by_node(EntityKind.CLIENT, node_name, namespace)

    def action_names_and_types_by_node(
        self, node_name: str, namespace: str, role: str = "server"
    ) -> list[tuple[str, list[str]]]:
        """Return (action, types) the node serves (`role` "server") or is a client of."""
        if role not in ("server", "client"):
            raise ValueError(f"role must be 'server' or 'client', got {role!r}")
        kind = EntityKind.PUBLISHER if role == "server" else EntityKind.SUBSCRIPTION
        result = []
        for topic, types in self._by_node(kind, node_name, namespace):
            if topic.endswith(_ACTION_SUFFIX):
                action_types = [
                    t[: -len(_FEEDBACK_TYPE_SUFFIX)]
                    for t in types
                    if t.endswith(_FEEDBACK_TYPE_SUFFIX)
                ]
                if action_types:
                    result.append((topic[: -len(_ACTION_SUFFIX)], action_types))
        return result

    # -- waiting ---------------------------------------------------------------------------------

    def wait_for(
        self,
        condition: Callable[[GraphView], bool],
        timeout_s: float,
        watch: Iterable[tuple[EntityKind, str]] | None = None,
    ) -> bool:
        """Block until `condition(graph)` holds or `timeout_s` passes; return whether it held.

        `watch` names the (kind, name) entries the condition depends on (a node's kind with its
        fully qualified name); only their changes re-check it. Without it every change does.
        The condition runs without the graph's lock, so it may call any query.
        """
        deadline = time.monotonic() + timeout_s
        event = threading.Event()
        keys: tuple[_WatchKey | None, ...] = (None,) if watch is None else tuple(watch)
        with self._lock:
            for key in keys:
                self._waiters.setdefault(key, set()).add(event)
        try:
            while True:
                # Cleared before the check: a change during the check sets it again, so no
                # change between the check and the wait goes unseen.
                event.clear()
                if condition(self):
                    return True
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                # The periodic re-check is a safety net only; changes wake the wait at once.
                event.wait(min(remaining, 0.5))
        finally:
            with self._lock:
                for key in keys:
                    waiters = self._waiters.get(key)
                    if waiters is not None:
                        waiters.discard(event)
                        if not waiters:
                            del self._waiters[key]

    def wait_for_node(self, fq_name: str, timeout_s: float) -> bool:
        """Wait until a node called `fq_name` is in the graph."""
        return self.wait_for(
            lambda g: g.node_present(fq_name), timeout_s, watch=[(EntityKind.NODE, fq_name)]
        )

    def node_present(self, fq_name: str) -> bool:
        """Return whether a node called `fq_name` is in the graph (a lookup by name)."""
        with self._lock:
            return bool(self._by_name.get((EntityKind.NODE, fq_name)))

    def node_zids(self, fq_name: str) -> list[str]:
        """Return the session ids of the nodes called `fq_name` (one per node of that name)."""
        with self._lock:
            return [e.zid for e in self._by_name.get((EntityKind.NODE, fq_name), {}).values()]

    def wait_for_service(
        self, service: str, timeout_s: float, type_name: str | None = None
    ) -> bool:
        """Wait until `service` has a server."""
        return self.wait_for(
            lambda g: bool(g.service_servers(service, type_name)),
            timeout_s,
            watch=[(EntityKind.SERVICE, service)],
        )

    def wait_for_publishers(
        self, topic: str, timeout_s: float, count: int = 1, type_name: str | None = None
    ) -> bool:
        """Wait until `topic` has at least `count` publishers."""
        return self.wait_for(
            lambda g: len(g.publishers(topic, type_name)) >= count,
            timeout_s,
            watch=[(EntityKind.PUBLISHER, topic)],
        )

    def wait_for_subscriptions(
        self, topic: str, timeout_s: float, count: int = 1, type_name: str | None = None
    ) -> bool:
        """Wait until `topic` has at least `count` subscriptions."""
        return self.wait_for(
            lambda g: len(g.subscriptions(topic, type_name)) >= count,
            timeout_s,
            watch=[(EntityKind.SUBSCRIPTION, topic)],
        )

    def wait_for_action_server(self, action: str, timeout_s: float) -> bool:
        """Wait until `action` has a server (its three services and feedback publisher)."""
        services = [f"{action}/_action/{s}" for s in ("send_goal", "cancel_goal", "get_result")]

        def ready(g: GraphView) -> bool:
            return bool(g.action_servers(action)) and all(g.service_servers(s) for s in services)

        watch = [(EntityKind.PUBLISHER, action + _ACTION_SUFFIX)]
        watch += [(EntityKind.SERVICE, s) for s in services]
        return self.wait_for(ready, timeout_s, watch=watch)
