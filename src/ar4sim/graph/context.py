"""Context: this process's place in the graph (one Zenoh session, its domain, its nodes).

A Context is passed to every node, never looked up globally; a process normally has one.
"""

from __future__ import annotations

import atexit
import itertools
import logging
import os
import threading
import weakref
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ar4sim.graph.errors import ContextClosedError, GraphError
from ar4sim.graph.held_sends import HeldSends
from ar4sim.graph.intra_process import IntraProcessBus
from ar4sim.graph.introspection import GraphView
from ar4sim.graph.liveliness import EntityKind, EntityToken
from ar4sim.graph.meeting_point import Standby
from ar4sim.graph.ros_args import RosArgs, parse_ros_args
from ar4sim.graph.sim_time import SimTimeFeeds
from ar4sim.graph.transport import TransportSettings, open_session
from ar4sim.graph.wall_ticks import WallTicks

if TYPE_CHECKING:
    from ar4sim.graph.node import Node
    from ar4sim.msgs import TypeStore

DOMAIN_ENV = "ROS_DOMAIN_ID"
_log = logging.getLogger("ar4sim.graph")


def _domain_from_env() -> int:
    text = os.environ.get(DOMAIN_ENV, "").strip()
    if not text:
        return 0
    if not text.isdigit() or not 0 <= int(text) <= 232:
        raise GraphError(f"{DOMAIN_ENV}={text!r} is not a domain id (an integer 0..232)")
    return int(text)


def _close_at_exit(ref: weakref.ReferenceType[Context]) -> None:
    context = ref()
    if context is not None:
        context.close()


def _close_when_main_ends(ref: weakref.ReferenceType[Context]) -> None:
    """Close the context when the main thread ends and no thread of the program goes on.

    Zenoh delivers to Python callbacks on threads of its own that are not daemons, so a script
    that ends without closing its context would wait for them forever (a ROS 2 script that
    never calls `rclpy.shutdown()` exits). A thread of the program's own that still runs keeps
    the context open, as it keeps the process alive.
    """
    current = threading.current_thread()
    for thread in threading.enumerate():
        if thread is current or thread.daemon or thread.name.endswith(_TRANSPORT_THREAD):
            continue
        return
    _close_at_exit(ref)


# The name zenoh-python gives the threads that run Python callbacks.
_TRANSPORT_THREAD = "(pyo3-closure)"
# Called as the main thread ends, before non-daemon threads are waited for (the hook
# concurrent.futures uses); private, so looked up with a fallback to plain atexit.
_register_main_end: Any = getattr(threading, "_register_atexit", None)


class Context:
    """One process's session on the graph of a domain.

    `domain_id` defaults to `ROS_DOMAIN_ID` (else 0). `router_endpoint` (default
    `AR4SIM_ROUTER`, else `tcp/127.0.0.1:7447`) is where processes meet (see `transport`);
    `listen_all_interfaces` (default `AR4SIM_LISTEN_ALL`) opens it beyond loopback. A `visitor`
    (a short-lived command) joins the meeting point but never holds it or takes it over. `args`
    are global ROS arguments (`--ros-args ...`) applied to every node, as `rclpy.init(args=...)`.
    """

    def __init__(
        self,
        domain_id: int | None = None,
        *,
        router_endpoint: str | None = None,
        listen_all_interfaces: bool | None = None,
        args: Sequence[str] | None = None,
        store: TypeStore | None = None,
        visitor: bool = False,
    ) -> None:
        if domain_id is None:
            domain_id = _domain_from_env()
        if isinstance(domain_id, bool) or not isinstance(domain_id, int) or domain_id < 0:
            raise GraphError(f"domain_id must be an integer >= 0, got {domain_id!r}")
        self.domain_id = domain_id
        self.global_args: RosArgs = parse_ros_args(list(args or []))
        self.settings = TransportSettings.from_env(router_endpoint, listen_all_interfaces,
                                                   visitor)
        self.session, self._opened_router = open_session(self.settings)
        # A long-lived process that joined takes the endpoint over when its holder leaves.
        self._standby: Standby | None = None
        if not (self._opened_router or visitor or self.settings.session_config_file
                or self.settings.joins_as_client()):
            self._standby = Standby(self.settings)
        self.zid = str(self.session.info.zid())
        self._store = store
        self._store_lock = threading.Lock()
        self._ids = itertools.count(0)
        self._bus = IntraProcessBus()
        self._sim_time = SimTimeFeeds()
        self.wall_ticks = WallTicks()
        """The process's periodic work on the host's time (goal monitors), on one thread."""
        self.held_sends = HeldSends()
        """Sends to other processes a thread may hold and send together (the world's batches)."""
        self._local_gids: set[bytes] = set()
        self._nodes: list[Node] = []
        self._lock = threading.Lock()
        self._closed = False
        self.duplicate_node_names = 0
        self.graph = GraphView(domain_id)
        self.graph.add_listener(self._on_graph_change)
        self.graph.start(self.session, joined=not self._opened_router)
        if self._standby is not None:
            self._standby.start()
        atexit.register(_close_at_exit, weakref.ref(self))
        if _register_main_end is not None:
            try:
                _register_main_end(_close_when_main_ends, weakref.ref(self))
            except RuntimeError:  # made while the interpreter shuts down: atexit is enough
                pass

    # -- pieces nodes use ----------------------------------------------------------------------

    @property
    def store(self) -> TypeStore:
        """Return the message type store (built on first use)."""
        if self._store is None:
            with self._store_lock:
                if self._store is None:
                    from ar4sim.msgs import default_store

                    self._store = default_store()
        return self._store

    def next_id(self) -> int:
        """Return a fresh node or entity id (one counter for both, as rmw_zenoh)."""
        return next(self._ids)

    def declare_token(self, token: EntityToken) -> Any:
        """Declare `token`'s liveliness key; return the Zenoh token."""
        self._check_open()
        declared = self.session.liveliness().declare_token(token.key())
        self.graph.add_local(token)
        return declared

    def _check_open(self) -> None:
        if self._closed:
            raise ContextClosedError("the Context is closed; create a new one")

    def _add_node(self, node: Node) -> None:
        with self._lock:
            self._check_open()
            self._nodes.append(node)

    def _remove_node(self, node: Node) -> None:
        with self._lock:
            if node in self._nodes:
                self._nodes.remove(node)

    def _name_in_use(self, fq_name: str) -> bool:
        """Return whether a live node (of this process, or another's token) has `fq_name`."""
        with self._lock:
            if any(n.get_fully_qualified_name() == fq_name for n in self._nodes):
                return True
        # Tokens of this process are left out: they may lag behind a node just destroyed.
        return any(zid != self.zid for zid in self.graph.node_zids(fq_name))

    def _warn_duplicate(self, fq_name: str) -> None:
        self.duplicate_node_names += 1
        _log.warning(
            "a node named %s is already in the graph of domain %d; names should be unique "
            "(%d duplicate node names seen by this process)",
            fq_name,
            self.domain_id,
            self.duplicate_node_names,
        )

    def _on_graph_change(self, token: EntityToken, alive: bool) -> None:
        # A node of another process that takes a name of ours: warn here too, as ROS does.
        if not alive or token.kind != EntityKind.NODE or token.zid == self.zid:
            return
        with self._lock:
            ours = [n.get_fully_qualified_name() for n in self._nodes]
        if token.node_fqn in ours:
            self._warn_duplicate(token.node_fqn)

    # -- life ----------------------------------------------------------------------------------

    @property
    def holds_router(self) -> bool:
        """Return whether this process now listens on the router endpoint (the meeting point)."""
        return self._opened_router or (self._standby is not None and self._standby.holds)

    @property
    def closed(self) -> bool:
        """Return whether `close` was called."""
        return self._closed

    def ok(self) -> bool:
        """Return True while the context is open (rclpy's `ok`)."""
        return not self._closed

    def nodes(self) -> list[Node]:
        """Return the nodes of this context."""
        with self._lock:
            return list(self._nodes)

    def close(self) -> None:
        """Destroy every node and close the session (idempotent)."""
        with self._lock:
            if self._closed:
                return
            nodes = list(self._nodes)
        for node in nodes:
            node.destroy_node()
        with self._lock:
            self._closed = True
        self.wall_ticks.close()
        self.graph.stop()
        if self._standby is not None:
            self._standby.close()
        self.session.close()

    shutdown = close

    def __enter__(self) -> Context:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()
