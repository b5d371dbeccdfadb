"""ROS parameters as a tree: a node's dotted names back into the nesting of their YAML.

A node's parameters are flat, dotted names; the configs that move_group and servo_node read
(planner configs, joint limits, controllers) are trees. One place turns the first into the
second, for every reader, and the second into the first (`flatten`, as a node is handed a
YAML mapping: for benches and tests that build a node's parameters from a config file).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any


class ParameterTreeError(ValueError):
    """Two parameters that cannot both be in one tree: a value that also has sub-parameters."""


def unflatten(flat: Mapping[str, Any], prefix: str) -> dict[str, Any]:
    """Return the nested mapping of every parameter under `prefix.` (the prefix dropped).

    Tuples become lists, as YAML gives them. Names are taken in sorted order, so a name always
    comes before those nested under it; one that nests under a value raises ParameterTreeError.
    """
    head = f"{prefix}."
    nested: dict[str, Any] = {}
    for name in sorted(flat):
        if not name.startswith(head):
            continue
        parts = name[len(head):].split(".")
        node = nested
        for part in parts[:-1]:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ParameterTreeError(
                    f"parameter {name!r} nests under {part!r}, which already has a value")
            node = child
        value = flat[name]
        node[parts[-1]] = list(value) if isinstance(value, tuple) else value
    return nested


def flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Return the dotted names of every value in nested `tree`, under `prefix.` if given."""
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping):
            flat.update(flatten(value, name))
        else:
            flat[name] = value
    return flat
