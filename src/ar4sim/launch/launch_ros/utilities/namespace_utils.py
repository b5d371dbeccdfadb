"""ROS namespace helpers of launch_ros's public API: joining and making namespaces absolute."""

from __future__ import annotations

from typing import overload


def is_root_namespace(ns: str) -> bool:
    """Return whether `ns` is the root namespace, '/'."""
    return ns == "/"


def is_namespace_absolute(ns: str) -> bool:
    """Return whether `ns` starts at the root."""
    return ns.startswith("/")


def prefix_namespace(base_ns: str | None, ns: str | None) -> str | None:
    """Return `ns` under `base_ns` when `ns` is relative, else `ns`; trailing '/' dropped.

    Either may be None (the other is returned); both None gives None. `prefix_namespace('a',
    'b')` is 'a/b', `prefix_namespace('/', 'b')` is '/b' and `prefix_namespace('a', '/b')` '/b'.
    """
    if base_ns is None and ns is None:
        return None
    if ns is None:
        joined = base_ns
    elif not base_ns or is_namespace_absolute(ns):
        joined = ns
    else:
        # The root as a base adds only its one '/': '/' + 'b', not '//b'.
        joined = ("" if is_root_namespace(base_ns) else base_ns) + "/" + ns
    assert joined is not None
    return joined if is_root_namespace(joined) else joined.rstrip("/")


@overload
def make_namespace_absolute(ns: str) -> str: ...
@overload
def make_namespace_absolute(ns: None) -> None: ...
@overload
def make_namespace_absolute(ns: str | None) -> str | None: ...


def make_namespace_absolute(ns: str | None) -> str | None:
    """Return `ns` with a leading '/' (None stays None)."""
    if ns is None or is_namespace_absolute(ns):
        return ns
    return "/" + ns
