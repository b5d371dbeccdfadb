"""Call a Python function with the launch context; it returns the entities to visit next."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

from ar4sim.launch.action import Action

if TYPE_CHECKING:
    from ar4sim.launch.launch_context import LaunchContext
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


class OpaqueFunction(Action):
    """Run `function(context, *args, **kwargs)` when visited; visit what it returns."""

    def __init__(
        self,
        *,
        function: Callable[..., Iterable[LaunchDescriptionEntity] | None],
        args: Iterable[Any] | None = None,
        kwargs: dict[str, Any] | None = None,
        **left_over: Any,
    ) -> None:
        super().__init__(**left_over)
        if not callable(function):
            raise TypeError(f"OpaqueFunction wants a callable, got {function!r}")
        self.__function = function
        self.__args = list(args or [])
        self.__kwargs = dict(kwargs or {})

    def describe(self) -> str:
        """Return `OpaqueFunction(name)`."""
        return f"OpaqueFunction({getattr(self.__function, '__qualname__', self.__function)!s})"

    def execute(self, context: LaunchContext) -> list[LaunchDescriptionEntity] | None:
        """Call the function and return its entities."""
        result = self.__function(context, *self.__args, **self.__kwargs)
        return None if result is None else list(result)
