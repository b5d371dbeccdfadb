"""A mapping whose keys are known up front and whose values are made on first use.

The store knows every type name at once but makes a message class or a service descriptor only
when it is asked for one: making them all is most of what building a store used to cost, and a
command uses a handful.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterable, Iterator, MutableMapping
from typing import Any, TypeVar

V = TypeVar("V")


class LazyMapping(MutableMapping[str, V]):
    """``{key: make(key)}`` for every known key, each value made once, on first access."""

    def __init__(self, keys: Iterable[str], make: Callable[[str], V]) -> None:
        """Know ``keys``; make the value of one with ``make(key)`` when it is first read."""
        # Insertion-ordered, as a dict of the values would be; None until made.
        self._values: dict[str, V | None] = dict.fromkeys(keys)
        self._made: set[str] = set()
        self._make = make
        # Two threads asking for one key at once must get one value (one class, not two).
        self._lock = threading.RLock()

    def __getitem__(self, key: str) -> V:
        if key in self._made:
            return self._values[key]  # type: ignore[return-value]
        if key not in self._values:
            raise KeyError(key)
        with self._lock:
            if key not in self._made:
                self._values[key] = self._make(key)
                self._made.add(key)
            return self._values[key]  # type: ignore[return-value]

    def __setitem__(self, key: str, value: V) -> None:
        with self._lock:
            self._values[key] = value
            self._made.add(key)

    def __delitem__(self, key: str) -> None:
        with self._lock:
            del self._values[key]
            self._made.discard(key)

    def __contains__(self, key: object) -> bool:
        return key in self._values

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def made(self) -> frozenset[str]:
        """Return the keys whose values have been made (or set) so far."""
        return frozenset(self._made)

    def __repr__(self) -> str:
        return f"<LazyMapping of {len(self._values)} keys, {len(self._made)} made>"

    def __reduce__(self) -> tuple[Any, ...]:
        # The keys and the maker travel; values are made again on use (classes and
        # descriptors do not pickle by value, and a lock does not pickle at all).
        return (LazyMapping, (list(self._values), self._make))
