"""The YAML front-end (`launch_yaml`): its Entity, its Parser, and reading a file with lines.

A file is `launch: [ {tag: {key: value, …}}, … ]`. Keys are attributes, except that a list of
mappings under a key is a list of nested elements (`param`, `remap`, `keep`, …) and
`children:` holds nested actions. YAML values already have types, so `get_attr` checks them
(as `launch_yaml` does) instead of coercing text; a number or bool is still accepted where
text is asked for. Each entity knows the file and line of its key, for errors.
"""

from __future__ import annotations

from typing import Any

import yaml

from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.frontend.entity import Entity, ReadTracker
from ar4sim.launch.frontend.errors import AttributeTypeError
from ar4sim.launch.frontend.parser import Parser, read_source
from ar4sim.launch.frontend.type_utils import check_is_list_entity


def _line(node: yaml.Node) -> int:
    return int(node.start_mark.line) + 1


def _construct(node: yaml.Node) -> Any:
    return yaml.constructor.SafeConstructor().construct_object(node, deep=True)


def _is_entity_list(node: yaml.Node) -> bool:
    return (
        isinstance(node, yaml.SequenceNode)
        and bool(node.value)
        and all(isinstance(item, yaml.MappingNode) for item in node.value)
    )


class YamlEntity(Entity):
    """One YAML element: a tag whose body is a mapping of keys, or a list of nested actions."""

    def __init__(
        self,
        body: yaml.Node,
        type_name: str,
        *,
        source: str,
        line: int,
        parent: YamlEntity | None = None,
    ) -> None:
        self.__type_name = type_name
        self.__parent = parent
        self.__source = source
        self.location = f"{source}:{line}"
        self.__read = ReadTracker(type_name, self.location)
        self.__keys: dict[str, tuple[yaml.Node, int]] = {}
        self.__items: list[yaml.Node] | None = None
        self.__children: list[Entity] | None = None
        if isinstance(body, yaml.SequenceNode):
            self.__items = list(body.value)
        elif isinstance(body, yaml.MappingNode):
            for key, value in body.value:
                self.__keys[str(key.value)] = (value, _line(key))
        elif not (isinstance(body, yaml.ScalarNode) and body.value in ("", "~", "null")):
            raise InvalidFrontendLaunchFileError(
                f"{self.location}: <{type_name}> must be a mapping of attributes or a list of "
                f"actions, not {body.value!r}"
            )

    @property
    def type_name(self) -> str:
        """Return the element's tag."""
        return self.__type_name

    @property
    def parent(self) -> YamlEntity | None:
        """Return the enclosing element, or None for the root."""
        return self.__parent

    @property
    def children(self) -> list[Entity]:
        """Return the nested actions: the body when it is a list, else its `children:` list."""
        if self.__children is None:
            items = self.__items
            if items is None:
                self.__read.asked.add("children")
                if "children" in self.__keys:
                    node, line = self.__keys["children"]
                    self.__read.read_names.add("children")
                    if not isinstance(node, yaml.SequenceNode):
                        raise AttributeTypeError(
                            f"{self.__source}:{line}: `children` of <{self.type_name}> must be "
                            "a list of actions"
                        )
                    items = list(node.value)
            self.__children = [self._action(item) for item in items or []]
        return list(self.__children)

    def _action(self, item: yaml.Node) -> YamlEntity:
        if not isinstance(item, yaml.MappingNode) or len(item.value) != 1:
            raise InvalidFrontendLaunchFileError(
                f"{self.__source}:{_line(item)}: each action is a mapping with one key, its "
                "tag (e.g. '- node: {pkg: …, exec: …}') (Subentities must be a dictionary with "
                "only one key, which is the entity type)"
            )
        key, body = item.value[0]
        return YamlEntity(body, str(key.value), source=self.__source, line=_line(key), parent=self)

    def get_attr(
        self,
        name: str,
        *,
        data_type: Any = str,
        optional: bool = False,
        can_be_str: bool = True,
    ) -> Any:
        """Return attribute `name`, checked to be a `data_type`; see `Entity.get_attr`."""
        self.__read.asked.add(name)
        if name not in self.__keys:
            if optional:
                return None
            raise self.__read.missing(name, data_type)
        self.__read.read_names.add(name)
        node, line = self.__keys[name]
        if check_is_list_entity(data_type):
            if isinstance(node, yaml.SequenceNode) and not node.value:
                return []  # `keep: []`: none of them
            if not _is_entity_list(node):
                raise AttributeTypeError(
                    f"{self.__source}:{line}: '{name}' of <{self.type_name}> must be a list of "
                    f"mappings (Attribute '{name}' of Entity '{self.type_name}' expected to be "
                    "a list of dictionaries.)"
                )
            return [
                YamlEntity(item, name, source=self.__source, line=_line(item), parent=self)
                for item in node.value
            ]
        value = _construct(node)
        if data_type is None:
            return value
        return self._checked(name, value, data_type, can_be_str, line)

    def _checked(self, name: str, value: Any, data_type: Any, can_be_str: bool, line: int) -> Any:
        from ar4sim.launch.utilities.type_utils import is_instance_of

        if data_type is str and isinstance(value, (bool, int, float)):
            # A YAML number or bool where text is wanted: the text it was written as.
            return ("true" if value else "false") if isinstance(value, bool) else str(value)
        if data_type is float and isinstance(value, int) and not isinstance(value, bool):
            return float(value)
        if is_instance_of(value, data_type, can_be_str=can_be_str):
            return value
        raise AttributeTypeError(
            f"{self.__source}:{line}: attribute '{name}' of <{self.type_name}> must be a "
            f"{getattr(data_type, '__name__', data_type)}, got {value!r} (Attribute '{name}' "
            f"of Entity '{self.type_name}' expected to be of type '{data_type}', got "
            f"'{type(value)}')"
        )

    def raw_attr(self, name: str, *, optional: bool = False) -> Any:
        """Return attribute `name` as the YAML value it is."""
        return self.get_attr(name, data_type=None, optional=optional)

    def assert_entity_completely_parsed(self) -> None:
        """Raise (a ValueError) naming the first key, or nested action, nobody read."""
        if self.__items is not None:
            if self.__children is None and self.__items:
                raise self.__read.unread_child(
                    "children", f"{self.__source}:{_line(self.__items[0])}"
                )
            return
        for name, (node, line) in self.__keys.items():
            if name in self.__read.read_names:
                continue
            where = f"{self.__source}:{line}"
            if _is_entity_list(node):
                raise self.__read.unread_child(name, where)
            raise self.__read.unread_attribute(name, where)


class YamlParser(Parser):
    """The YAML front-end: `*.launch.yaml`, `*.yaml`, `*.yml` and `*.launch` files."""

    @classmethod
    def load(cls, file: Any) -> tuple[Entity, Parser]:
        """Return (root entity, parser) for a YAML file given as a path or an open file."""
        text, source = read_source(file)
        return load_yaml(text, source), cls()

    @classmethod
    def get_file_extensions(cls) -> set[str]:
        """Return the file extensions of YAML launch files."""
        return {"launch.yaml", "launch.yml", "yaml", "yml", "launch"}


def load_yaml(text: str, source: str) -> YamlEntity:
    """Return the root entity of YAML `text`; `source` names it in errors."""
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as exc:
        raise InvalidFrontendLaunchFileError(f"{source}: not valid YAML: {exc}") from exc
    if not isinstance(node, yaml.MappingNode) or len(node.value) != 1:
        raise InvalidFrontendLaunchFileError(
            f"{source}:1: a launch YAML file is one mapping, 'launch:' with a list of actions "
            "(Expected only one root)"
        )
    key, body = node.value[0]
    return YamlEntity(body, str(key.value), source=source, line=_line(key))
