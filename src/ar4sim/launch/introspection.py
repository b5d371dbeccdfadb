"""Print a launch description as a tree without running anything (`ar4sim launch -p`).

Like `ros2 launch -p`, nothing is evaluated: substitutions show as their descriptions, included
files appear only when their path is plain text. Where a group pushes a plain-text namespace,
the nodes under it show the namespace they will get.
"""

from __future__ import annotations

from collections.abc import Sequence

from ar4sim.launch.action import Action
from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity


def format_launch_description(entity: LaunchDescriptionEntity) -> str:
    """Return the entity tree of `entity`, one line per entity."""
    lines = [_line(entity, None)]
    _children(entity, "", None, lines)
    return "\n".join(lines)


def _line(entity: LaunchDescriptionEntity, namespace: str | None) -> str:
    from ar4sim.launch.launch_ros.actions.node import Node

    text = (
        entity.describe_in_namespace(namespace) if isinstance(entity, Node) else entity.describe()
    )
    if isinstance(entity, Action) and entity.condition is not None:
        text += f"  [only if {entity.condition.describe()}]"
    return text


def _children(
    entity: LaunchDescriptionEntity, indent: str, namespace: str | None, lines: list[str]
) -> None:
    from ar4sim.launch.launch_ros.actions.push_ros_namespace import PushRosNamespace
    from ar4sim.launch.launch_ros.namespaces import make_namespace_absolute, prefix_namespace
    from ar4sim.launch.utilities.plain_text import plain_text

    groups: list[tuple[str | None, Sequence[LaunchDescriptionEntity]]] = [
        (None, entity.describe_sub_entities())
    ]
    groups += list(entity.describe_conditional_sub_entities())
    items: list[tuple[str | None, LaunchDescriptionEntity]] = []
    for reason, subs in groups:
        items.extend((reason, sub) for sub in subs)
    for index, (reason, sub) in enumerate(items):
        last = index == len(items) - 1
        branch, carry = ("└── ", "    ") if last else ("├── ", "│   ")
        label = f"({reason}) " if reason else ""
        lines.append(f"{indent}{branch}{label}{_line(sub, namespace)}")
        _children(sub, indent + carry, namespace, lines)
        pushed = plain_text(sub.namespace) if isinstance(sub, PushRosNamespace) else None
        if pushed is not None:
            namespace = make_namespace_absolute(prefix_namespace(namespace, pushed))
