"""Read a ROS 2 launch YAML file into an Entity tree, keeping each mapping's line number.

The file is `launch: [ {tag: {attributes…}}, … ]`; a list of mappings under a key (`param`,
`remap`, `arg`, …) holds child elements named for the key, and `children:` holds nested actions.
"""

from __future__ import annotations

from typing import Any

from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.frontend.entity import Entity


def load_yaml(text: str, source: str) -> Entity:
    """Return the root Entity of YAML `text`; `source` names it in errors."""
    import yaml

    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as exc:
        raise InvalidFrontendLaunchFileError(f"{source}: not valid YAML: {exc}") from exc
    if not isinstance(node, yaml.MappingNode) or len(node.value) != 1:
        raise InvalidFrontendLaunchFileError(
            f"{source}:1: a launch YAML file is one mapping, 'launch:' with a list of actions"
        )
    key, value = node.value[0]
    return _tagged(key.value, value, key.start_mark.line + 1, source)


def _location(source: str, line: int) -> str:
    return f"{source}:{line}"


def _tagged(tag: str, node: Any, line: int, source: str) -> Entity:
    """Build the entity `tag` whose body is `node` (a mapping, a list for `launch`, or null)."""
    import yaml

    attributes: dict[str, Any] = {}
    lines: dict[str, str] = {}
    child_lists: dict[str, list[Entity]] = {}
    children: list[Entity] = []
    if isinstance(node, yaml.SequenceNode):
        children = [_list_item(item, source) for item in node.value]
    elif isinstance(node, yaml.MappingNode):
        for key_node, value_node in node.value:
            key = key_node.value
            here = key_node.start_mark.line + 1
            if key == "children" and isinstance(value_node, yaml.SequenceNode):
                children = [_list_item(item, source) for item in value_node.value]
            elif (
                isinstance(value_node, yaml.SequenceNode)
                and value_node.value
                and all(isinstance(item, yaml.MappingNode) for item in value_node.value)
            ):
                child_lists[key] = [
                    _tagged(key, item, item.start_mark.line + 1, source)
                    for item in value_node.value
                ]
            else:
                attributes[key] = yaml.safe_load(yaml.serialize(value_node))
                lines[key] = _location(source, here)
    elif not (isinstance(node, yaml.ScalarNode) and node.value in ("", "~", "null")):
        raise InvalidFrontendLaunchFileError(
            f"{_location(source, line)}: <{tag}> must be a mapping of attributes"
        )
    return Entity(
        tag,
        attributes=attributes,
        location=_location(source, line),
        child_lists=child_lists,
        children=children,
        attribute_locations=lines,
    )


def _list_item(item: Any, source: str) -> Entity:
    import yaml

    if not isinstance(item, yaml.MappingNode) or len(item.value) != 1:
        raise InvalidFrontendLaunchFileError(
            f"{_location(source, item.start_mark.line + 1)}: each action is a mapping with one "
            "key, its tag (e.g. '- node: {pkg: …, exec: …}')"
        )
    key, value = item.value[0]
    return _tagged(key.value, value, key.start_mark.line + 1, source)
