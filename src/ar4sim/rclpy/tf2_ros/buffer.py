"""tf2_ros's Buffer: a BufferCore that lookups can wait on, by the clock of a node or the wall.

A wait re-checks whenever a transform is stored (and at least every `_POLL_S`, so that a clock
which jumps or a deadline in sim time is seen); waits that give up return False or raise the
lookup's own error, as tf2_ros's do.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from ..clock import Clock
from ..duration import Duration
from ..task import Future
from .buffer_core import NS_PER_S, BufferCore, time_to_ns

_POLL_S = 0.02
_JUMP_BACK_NS = 3 * NS_PER_S
"""A clock that goes back further than this while waiting (a bag looping) ends the wait."""


class Buffer(BufferCore):
    """Transforms over `cache_time` (default 10 s), waited for by `node`'s clock (or the wall)."""

    def __init__(self, cache_time: Duration | None = None, node: Any = None) -> None:
        super().__init__(cache_time)
        self._new_data = threading.Condition()
        self._callbacks_lock = threading.Lock()
        self._new_data_callbacks: list[Callable[[], None]] = []
        # tf2_ros also offers the tree on the service `tf2_frames` (tf2_msgs/srv/FrameGraph)
        # where a node is given; that interface is not in the message store, so it is left out.
        self.clock: Any = node.get_clock() if node is not None else Clock()

    # -- storing, and waking whoever waits -------------------------------------------------------

    def set_transform(self, transform: Any, authority: str) -> None:
        """Store a dynamic transform and wake the waits."""
        super().set_transform(transform, authority)
        self._notify()

    def set_transform_static(self, transform: Any, authority: str) -> None:
        """Store a static transform and wake the waits."""
        super().set_transform_static(transform, authority)
        self._notify()

    def _notify(self) -> None:
        with self._new_data:
            self._new_data.notify_all()
        with self._callbacks_lock:
            callbacks = list(self._new_data_callbacks)
        for callback in callbacks:
            callback()

    # -- lookups that wait -----------------------------------------------------------------------

    def lookup_transform(
        self, target_frame: str, source_frame: str, time: Any, timeout: Duration = Duration()
    ) -> Any:
        """Return the TransformStamped of `source_frame` in `target_frame` at `time` (0: latest).

        Waits up to `timeout` for the transform, then raises tf2's error where there is none.
        """
        self.can_transform(target_frame, source_frame, time, timeout)
        return self.lookup_transform_core(target_frame, source_frame, time)

    def lookup_transform_full(
        self, target_frame: str, target_time: Any, source_frame: str, source_time: Any,
        fixed_frame: str, timeout: Duration = Duration(),
    ) -> Any:
        """Return `source_frame` at `source_time` in `target_frame` at `target_time`."""
        self.can_transform_full(
            target_frame, target_time, source_frame, source_time, fixed_frame, timeout)
        return self.lookup_transform_full_core(
            target_frame, target_time, source_frame, source_time, fixed_frame)

    def can_transform(
        self, target_frame: str, source_frame: str, time: Any, timeout: Duration = Duration(),
        return_debug_tuple: bool = False,
    ) -> Any:
        """Return whether the transform is available, waiting up to `timeout` for it.

        With `return_debug_tuple`, return (available, why not) instead.
        """
        def check() -> tuple[bool, str]:
            return self.can_transform_core(target_frame, source_frame, time)

        result = self._wait(check, timeout)
        return result if return_debug_tuple else result[0]

    def can_transform_full(
        self, target_frame: str, target_time: Any, source_frame: str, source_time: Any,
        fixed_frame: str, timeout: Duration = Duration(), return_debug_tuple: bool = False,
    ) -> Any:
        """Return whether the full transform is available, waiting up to `timeout` for it."""
        def check() -> tuple[bool, str]:
            return self.can_transform_full_core(
                target_frame, target_time, source_frame, source_time, fixed_frame)

        result = self._wait(check, timeout)
        return result if return_debug_tuple else result[0]

    def _wait(self, check: Callable[[], tuple[bool, str]], timeout: Any) -> tuple[bool, str]:
        timeout_ns = time_to_ns(timeout, "timeout")
        result = check()
        if result[0] or timeout_ns <= 0:
            return result
        start_ns = self.clock.now().nanoseconds
        while True:
            with self._new_data:
                result = check()
                now_ns = self.clock.now().nanoseconds
                if (result[0] or now_ns >= start_ns + timeout_ns
                        or now_ns + _JUMP_BACK_NS < start_ns):
                    return result
                self._new_data.wait(_POLL_S)

    # -- futures -------------------------------------------------------------------------------

    def wait_for_transform_async(self, target_frame: str, source_frame: str, time: Any) -> Future:
        """Return a Future that becomes True once the transform is available."""
        def check() -> tuple[bool, str]:
            return self.can_transform_core(target_frame, source_frame, time)

        return self._future_for(check)

    def wait_for_transform_full_async(
        self, target_frame: str, target_time: Any, source_frame: str, source_time: Any,
        fixed_frame: str,
    ) -> Future:
        """Return a Future that becomes True once the full transform is available."""
        def check() -> tuple[bool, str]:
            return self.can_transform_full_core(
                target_frame, target_time, source_frame, source_time, fixed_frame)

        return self._future_for(check)

    async def lookup_transform_async(
        self, target_frame: str, source_frame: str, time: Any
    ) -> Any:
        """Wait (in a coroutine) until the transform is available, then return it."""
        await self.wait_for_transform_async(target_frame, source_frame, time)
        return self.lookup_transform_core(target_frame, source_frame, time)

    async def lookup_transform_full_async(
        self, target_frame: str, target_time: Any, source_frame: str, source_time: Any,
        fixed_frame: str,
    ) -> Any:
        """Wait (in a coroutine) until the full transform is available, then return it."""
        await self.wait_for_transform_full_async(
            target_frame, target_time, source_frame, source_time, fixed_frame)
        return self.lookup_transform_full_core(
            target_frame, target_time, source_frame, source_time, fixed_frame)

    def _future_for(self, check: Callable[[], tuple[bool, str]]) -> Future:
        future: Future = Future()
        if check()[0]:
            future.set_result(True)
            return future

        def on_new_data() -> None:
            try:
                if check()[0]:
                    future.set_result(True)
            except Exception as exc:  # a bad argument ends the wait with the error
                future.set_exception(exc)

        def forget(_: Any) -> None:
            with self._callbacks_lock:
                if on_new_data in self._new_data_callbacks:
                    self._new_data_callbacks.remove(on_new_data)

        with self._callbacks_lock:
            self._new_data_callbacks.append(on_new_data)
        future.add_done_callback(forget)
        on_new_data()  # data may have come between the first check and the registration
        return future

    # -- conversions -----------------------------------------------------------------------------

    def transform(self, object_stamped: Any, target_frame: str, timeout: Duration = Duration(),
                  new_type: Any = None) -> Any:
        """Not provided: it needs tf2_geometry_msgs' conversions."""
        raise NotImplementedError(
            "tf2_ros.Buffer.transform: the tf2_geometry_msgs conversions are not provided; "
            "look the transform up with lookup_transform and apply it"
        )

    def transform_full(self, object_stamped: Any, target_frame: str, target_time: Any,
                       fixed_frame: str, timeout: Duration = Duration(),
                       new_type: Any = None) -> Any:
        """Not provided: it needs tf2_geometry_msgs' conversions."""
        raise NotImplementedError(
            "tf2_ros.Buffer.transform_full: the tf2_geometry_msgs conversions are not provided; "
            "look the transform up with lookup_transform_full and apply it"
        )
