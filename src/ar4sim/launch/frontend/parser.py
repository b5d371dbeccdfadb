"""Turn an Entity tree (from XML or YAML) into a LaunchDescription, one parse per tag."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.frontend.entity import Entity
from ar4sim.launch.frontend.registry import FrontendRegistry, default_registry
from ar4sim.launch.frontend.substitution_grammar import parse_substitution_text

if TYPE_CHECKING:
    from ar4sim.launch.action import Action
    from ar4sim.launch.condition import Condition
    from ar4sim.launch.launch_description import LaunchDescription
    from ar4sim.launch.substitution import Substitution


class Parser:
    """Builds actions from entities through the classes the registry maps their tags to."""

    def __init__(self, registry: FrontendRegistry | None = None) -> None:
        self.registry = registry or default_registry()

    def parse_substitution(self, value: str, location: str = "<text>") -> list[Substitution]:
        """Return the substitutions in `value` (`$(var x)/y` and so on)."""
        return parse_substitution_text(value, self.registry, location)

    def text(
        self, entity: Entity, name: str, *, optional: bool = False
    ) -> list[Substitution] | None:
        """Return attribute `name` of `entity` parsed into substitutions (None if absent)."""
        value = entity.get_attr(name, optional=optional)
        if value is None:
            return None
        return self.parse_substitution(value, entity.location)

    def required_text(self, entity: Entity, name: str) -> list[Substitution]:
        """Return attribute `name` parsed into substitutions; raise if absent."""
        result = self.text(entity, name)
        assert result is not None
        return result

    def value(self, entity: Entity, name: str, *, optional: bool = False) -> Any:
        """Return a value attribute: text becomes substitutions, YAML lists and scalars stay."""
        raw = entity.get_attr(name, data_type=None, optional=optional)
        return self.parse_if_substitutions(raw, entity.location)

    def parse_if_substitutions(self, raw: Any, location: str = "<text>") -> Any:
        """Return `raw` with every string in it parsed into substitutions."""
        if isinstance(raw, str):
            return self.parse_substitution(raw, location)
        if isinstance(raw, list):
            return [self.parse_if_substitutions(item, location) for item in raw]
        return raw

    def parse_condition(self, entity: Entity) -> Condition | None:
        """Return the condition the `if` or `unless` attribute spells, or None."""
        from ar4sim.launch.conditions.if_condition import IfCondition
        from ar4sim.launch.conditions.unless_condition import UnlessCondition

        if_text = self.text(entity, "if", optional=True)
        unless_text = self.text(entity, "unless", optional=True)
        if if_text is not None and unless_text is not None:
            raise entity.error(f"<{entity.type_name}> has both 'if' and 'unless'; give one")
        if if_text is not None:
            return IfCondition(if_text)
        if unless_text is not None:
            return UnlessCondition(unless_text)
        return None

    def parse_action(self, entity: Entity) -> Action:
        """Build the action for `entity`; raise on an unknown tag or an attribute nobody read."""
        cls = self.registry.action_class(entity.type_name)
        if cls is None:
            known = ", ".join(sorted(self.registry.actions))
            raise InvalidFrontendLaunchFileError(
                f"{entity.location}: unknown tag <{entity.type_name}>; known tags: {known}"
            )
        action: Action = cls.parse(entity, self)  # type: ignore[attr-defined]
        entity.assert_entity_completely_parsed()
        action.source_location = entity.location
        return action

    def parse_description(self, root: Entity) -> LaunchDescription:
        """Build the LaunchDescription of a `<launch>` root element."""
        from ar4sim.launch.launch_description import LaunchDescription

        if root.type_name != "launch":
            raise root.error(f"the root element must be <launch>, not <{root.type_name}>")
        root.get_attr("version", optional=True)
        entities = [self.parse_action(child) for child in root.children]
        root.assert_entity_completely_parsed()
        return LaunchDescription(entities)
