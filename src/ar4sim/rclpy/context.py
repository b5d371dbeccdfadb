"""Context (rclpy's): uninitialised until `init`, then one graph Context, until `shutdown`."""

from __future__ import annotations

import sys
import threading
import weakref
from collections.abc import Callable
from types import MethodType
from typing import Any

from ar4sim.graph.context import Context as GraphContext
from ar4sim.rclpy.impl.rcl_error import RCLError


class Context:
    """A ROS context: `init(args)` opens the graph session, `shutdown()` closes it."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._graph: GraphContext | None = None
        self._shutdown_event = threading.Event()
        self._callbacks: list[Any] = []

    @property
    def handle(self) -> GraphContext | None:
        """Return the graph Context under this one (None before `init`)."""
        return self._graph

    def init(
        self,
        args: list[str] | None = None,
        *,
        initialize_logging: bool = True,
        domain_id: int | None = None,
    ) -> None:
        """Open the graph session; `args` (default `sys.argv`) may hold `--ros-args ...`."""
        with self._lock:
            if domain_id is not None and domain_id < 0:
                raise RuntimeError(f"Domain id ({domain_id}) should not be lower than zero.")
            if self._graph is not None:
                raise RuntimeError("Context.init() must only be called once")
            self._graph = GraphContext(domain_id, args=list(sys.argv if args is None else args))
        from ar4sim.rclpy.signals import _track_context

        _track_context(self)

    def _graph_context(self) -> GraphContext:
        """Return the open graph Context; NotInitializedException when there is none."""
        from ar4sim.rclpy.exceptions import NotInitializedException

        graph = self._graph
        if graph is None or graph.closed:
            raise NotInitializedException("cannot create node")
        return graph

    def ok(self) -> bool:
        """Return whether the context is initialised and not shut down."""
        graph = self._graph
        return graph is not None and graph.ok()

    def shutdown(self) -> None:
        """Close the graph session (its nodes are destroyed) and run the shutdown callbacks."""
        graph = self._graph
        if graph is None:
            raise RuntimeError("Context must be initialized before it can be shutdown")
        with self._lock:
            if graph.closed:
                raise RCLError(
                    "failed to shutdown: rcl_shutdown already called on the given context"
                )
            self._shutdown_event.set()
        graph.close()
        self._call_on_shutdown_callbacks()

    def try_shutdown(self) -> None:
        """Shut down unless already shut down."""
        graph = self._graph
        if graph is not None and not graph.closed:
            try:
                self.shutdown()
            except RCLError:
                pass  # another thread was first

    def _call_on_shutdown_callbacks(self) -> None:
        with self._lock:
            callbacks, self._callbacks = self._callbacks, []
        for entry in callbacks:
            callback = entry() if isinstance(entry, weakref.WeakMethod) else entry
            if callback is not None:
                callback()

    def on_shutdown(self, callback: Callable[[], None]) -> None:
        """Call `callback()` at shutdown (a bound method is held weakly); at once if shut down."""
        if not callable(callback):
            raise TypeError(f"callback should be a callable, got {type(callback)}")
        with self._lock:
            if not self._shutdown_event.is_set():
                entry = (
                    weakref.WeakMethod(callback) if isinstance(callback, MethodType) else callback
                )
                self._callbacks.append(entry)
                return
        callback()

    def get_domain_id(self) -> int:
        """Return the domain id; RuntimeError before `init`."""
        if self._graph is None:
            raise RuntimeError("Context must be initialized before it can have a domain id")
        return self._graph.domain_id

    def destroy(self) -> None:
        """Release the context (shut down if still open)."""
        self.try_shutdown()

    def __enter__(self) -> Context:
        if self._graph is None:
            self.init()
        return self

    def __exit__(self, *_exc: object) -> None:
        self.try_shutdown()
