"""Entities a lifecycle node carries through its transitions (rclpy.lifecycle.managed_entity)."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

from ar4sim.graph.lifecycle import CallbackReturn

if TYPE_CHECKING:
    from ar4sim.rclpy.lifecycle.node import LifecycleState

_F = TypeVar("_F", bound=Callable[..., Any])


class ManagedEntity:
    """Something a lifecycle node tells of each transition; every hook accepts by default."""

    def on_configure(self, state: LifecycleState) -> CallbackReturn:
        """Accept configure."""
        return CallbackReturn.SUCCESS

    def on_cleanup(self, state: LifecycleState) -> CallbackReturn:
        """Accept cleanup."""
        return CallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> CallbackReturn:
        """Accept shutdown."""
        return CallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> CallbackReturn:
        """Accept activate."""
        return CallbackReturn.SUCCESS

    def on_deactivate(self, state: LifecycleState) -> CallbackReturn:
        """Accept deactivate."""
        return CallbackReturn.SUCCESS

    def on_error(self, state: LifecycleState) -> CallbackReturn:
        """Accept error processing."""
        return CallbackReturn.SUCCESS


class SimpleManagedEntity(ManagedEntity):
    """An entity enabled while its node is active."""

    def __init__(self) -> None:
        self._enabled = False

    def on_activate(self, state: LifecycleState) -> CallbackReturn:
        """Enable the entity."""
        self._enabled = True
        return CallbackReturn.SUCCESS

    def on_deactivate(self, state: LifecycleState) -> CallbackReturn:
        """Disable the entity."""
        self._enabled = False
        return CallbackReturn.SUCCESS

    @property
    def is_activated(self) -> bool:
        """Return whether the entity is enabled."""
        return self._enabled

    @staticmethod
    def when_enabled(
        wrapped: _F | None = None, *, when_not_enabled: Callable[[], Any] | None = None
    ) -> Any:
        """Decorate a method so that it runs only while its entity is enabled."""

        def decorator(method: _F) -> _F:
            @functools.wraps(method)
            def only_when_enabled(self: SimpleManagedEntity, *args: Any, **kwargs: Any) -> Any:
                if not self._enabled:
                    return when_not_enabled() if when_not_enabled is not None else None
                return method(self, *args, **kwargs)

            return only_when_enabled  # type: ignore[return-value]

        return decorator if wrapped is None else decorator(wrapped)
