"""ROS names: joining a pushed namespace with a node's own, the way launch_ros does."""

from __future__ import annotations

import re

from ar4sim.launch.errors import LaunchError

_VALID = re.compile(r"^/?([A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*)?/?$")


def prefix_namespace(base: str | None, namespace: str | None) -> str | None:
    """Return `namespace` under `base`; an absolute `namespace` stays as it is."""
    if namespace is None:
        return base
    if base is None or namespace.startswith("/"):
        return namespace
    if not namespace:
        return base
    return base.rstrip("/") + "/" + namespace


def make_namespace_absolute(namespace: str | None) -> str:
    """Return `namespace` with a leading '/' and no trailing one ('/' for none)."""
    if not namespace:
        return "/"
    text = "/" + namespace.strip("/")
    return text


def check_namespace(namespace: str, where: str) -> str:
    """Return `namespace`; raise LaunchError naming `where` when it is not a valid ROS name."""
    if not _VALID.match(namespace) or "//" in namespace:
        raise LaunchError(
            f"{where}: '{namespace}' is not a valid namespace (letters, digits and '_' "
            "between '/', not starting with a digit)"
        )
    return namespace
