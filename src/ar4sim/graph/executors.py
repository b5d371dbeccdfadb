"""Executors: run the callbacks of their nodes' subscriptions, timers, services and clients.

An entity with work (a message, a request, a due timer) puts itself on the executor's ready
queue; the executor takes one unit of work from it and runs it. A callback that raises is logged
with its traceback and counted, and the executor goes on.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Protocol

from ar4sim.graph.callback_groups import CallbackGroup
from ar4sim.graph.future import Future

if TYPE_CHECKING:
    from ar4sim.graph.node import Node
    from ar4sim.graph.timer import Timer


class Waitable(Protocol):
    """What an executor runs: an entity that hands out one unit of work at a time."""

    callback_group: CallbackGroup

    def _take(self) -> Callable[[], Any] | None: ...

    def _pending(self) -> int: ...


_IDLE_WAIT_S = 0.25
"""Longest sleep without a wake-up, so shutdown and newly added timers are noticed."""


class Executor:
    """Shared machinery of the executors: nodes, the ready queue, dispatch, error isolation."""

    def __init__(self) -> None:
        self._nodes: list[Node] = []
        self._ready: queue.SimpleQueue[Waitable | None] = queue.SimpleQueue()
        self._shutdown = threading.Event()
        self._deferred: dict[int, list[Waitable]] = {}
        self._deferred_ids: set[int] = set()
        self._deferred_lock = threading.Lock()
        self.error_count = 0
        self._error_lock = threading.Lock()

    # -- nodes ---------------------------------------------------------------------------------

    def add_node(self, node: Node) -> bool:
        """Run the callbacks of `node` here; return False if it already was."""
        if node in self._nodes:
            return False
        node._set_executor(self)
        self._nodes.append(node)
        for entity in node._waitables():
            for _ in range(entity._pending()):
                self._ready.put(entity)
        return True

    def remove_node(self, node: Node) -> None:
        """Stop running the callbacks of `node`."""
        if node in self._nodes:
            self._nodes.remove(node)
            node._set_executor(None)

    def get_nodes(self) -> list[Node]:
        """Return the nodes of this executor."""
        return list(self._nodes)

    def _notify(self, entity: Waitable | None) -> None:
        """Wake the executor: `entity` has work (None only wakes)."""
        self._ready.put(entity)

    def wake(self) -> None:
        """Wake a waiting spin (e.g. after a future completed elsewhere)."""
        self._ready.put(None)

    # -- running -------------------------------------------------------------------------------

    def _timers(self) -> list[Timer]:
        """Return the timers to watch: those of the nodes, less those waiting for their group."""
        deferred = self._deferred_ids
        return [t for node in self._nodes for t in node._timers if id(t) not in deferred]

    def _wait_s(self, timeout_s: float | None, timers: list[Timer]) -> float:
        wait = _IDLE_WAIT_S if timeout_s is None else max(0.0, timeout_s)
        for timer in timers:
            due = timer.wall_s_until_ready()
            if due is not None and due < wait:
                wait = due
        return wait

    def _execute(self, entity: Waitable) -> bool:
        """Run one unit of work of `entity` if its group allows; return whether it ran."""
        group = entity.callback_group
        if not group.beginning_execution():
            with self._deferred_lock:
                if id(entity) not in self._deferred_ids:
                    self._deferred_ids.add(id(entity))
                    self._deferred.setdefault(id(group), []).append(entity)
            # The running callback may have ended meanwhile, before this one was deferred.
            if group.beginning_execution():
                group.ending_execution()
                self._requeue_deferred(group)
            return False
        try:
            work = entity._take()
            if work is None:
                return False
            try:
                work()
            except Exception:
                with self._error_lock:
                    self.error_count += 1
                node = getattr(entity, "node", None)
                where = f" of node {node.get_fully_qualified_name()}" if node else ""
                logger = node.get_logger() if node else None
                message = (
                    f"a {type(entity).__name__} callback{where} raised "
                    f"(error {self.error_count} of this executor); going on"
                )
                if logger is not None:
                    logger.error(message, exc_info=True)
                else:
                    import logging

                    logging.getLogger("ar4sim.graph.executor").exception(message)
            return True
        finally:
            group.ending_execution()
            self._requeue_deferred(group)

    def _requeue_deferred(self, group: CallbackGroup) -> None:
        with self._deferred_lock:
            waiting = self._deferred.pop(id(group), None)
            for other in waiting or ():
                self._deferred_ids.discard(id(other))
        # Notifications that arrived while an entity waited were folded into its one deferral:
        # queue it once per unit of work it still holds, or those units would wait for a new one.
        for other in waiting or ():
            for _ in range(max(1, other._pending())):
                self._ready.put(other)

    def _run_due_timers(self, timers: list[Timer]) -> bool:
        ran = False
        for timer in timers:
            if timer.is_ready():
                ran = self._execute(timer) or ran
        return ran

    def spin_once(self, timeout_s: float | None = None) -> None:
        """Wait up to `timeout_s` (None: until something happens) and run what is ready."""
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while not self._shutdown.is_set():
            timers = self._timers()
            if self._run_due_timers(timers):
                return
            remaining = None if deadline is None else deadline - time.monotonic()
            if remaining is not None and remaining <= 0:
                try:
                    entity = self._ready.get_nowait()
                except queue.Empty:
                    return
            else:
                try:
                    entity = self._ready.get(timeout=self._wait_s(remaining, timers))
                except queue.Empty:
                    continue
            if entity is None:  # a wake-up: let the caller look at what changed
                self._run_due_timers(self._timers())
                return
            if self._execute(entity):
                return

    def spin(self) -> None:
        """Run callbacks until `shutdown` (or the process is interrupted)."""
        while not self._shutdown.is_set():
            self.spin_once(_IDLE_WAIT_S)

    def spin_until_future_complete(
        self, future: Future[Any], timeout_s: float | None = None
    ) -> bool:
        """Run callbacks until `future` is done or `timeout_s` passed; return whether done."""
        future.add_done_callback(lambda _f: self.wake())
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while not future.done() and not self._shutdown.is_set():
            remaining = None if deadline is None else deadline - time.monotonic()
            if remaining is not None and remaining <= 0:
                break
            self.spin_once(_IDLE_WAIT_S if remaining is None else min(remaining, _IDLE_WAIT_S))
        return future.done()

    def shutdown(self, timeout_s: float | None = None) -> bool:
        """Stop spinning and detach the nodes; return True (rclpy's signature)."""
        self._shutdown.set()
        for _ in range(64):
            self._ready.put(None)
        for node in list(self._nodes):
            self.remove_node(node)
        return True

    @property
    def is_shutdown(self) -> bool:
        """Return whether `shutdown` was called."""
        return self._shutdown.is_set()


class SingleThreadedExecutor(Executor):
    """Runs every callback in the thread that spins."""


class MultiThreadedExecutor(Executor):
    """Runs callbacks in `num_threads` threads; callback groups say what may overlap."""

    def __init__(self, num_threads: int | None = None) -> None:
        super().__init__()
        import os

        # Blocking callbacks (an action's execute) must not starve the rest: at least four.
        self.num_threads = num_threads or max(4, os.cpu_count() or 4)

    def _worker(self, stop: threading.Event) -> None:
        while not self._shutdown.is_set() and not stop.is_set():
            Executor.spin_once(self, _IDLE_WAIT_S)

    def _run_workers(self, done: threading.Event, timeout_s: float | None) -> None:
        stop = threading.Event()
        threads = [
            threading.Thread(target=self._worker, args=(stop,), daemon=True, name=f"executor-{i}")
            for i in range(self.num_threads)
        ]
        for thread in threads:
            thread.start()
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        try:
            while not done.is_set() and not self._shutdown.is_set():
                remaining = _IDLE_WAIT_S if deadline is None else deadline - time.monotonic()
                if remaining <= 0:
                    break
                done.wait(min(remaining, _IDLE_WAIT_S))
        finally:
            stop.set()
            for _ in threads:
                self._ready.put(None)
            for thread in threads:
                thread.join()

    def spin(self) -> None:
        """Run callbacks in the worker threads until `shutdown`."""
        self._run_workers(self._shutdown, None)

    def spin_until_future_complete(
        self, future: Future[Any], timeout_s: float | None = None
    ) -> bool:
        """Run callbacks in the worker threads until `future` is done or `timeout_s` passed."""
        done = threading.Event()
        future.add_done_callback(lambda _f: done.set())
        self._run_workers(done, timeout_s)
        return future.done()
