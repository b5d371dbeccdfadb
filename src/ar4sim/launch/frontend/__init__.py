"""The markup front-ends (XML, YAML): entities, the parser, and the tag decorators.

A user's own action or substitution becomes available to markup files by decorating it with
`expose_action(tag)` or `expose_substitution(name)` and giving it a `parse` classmethod; pass
it to `Parser(default_registry().with_classes([...]))`.
"""

from ar4sim.launch.frontend.entity import Entity
from ar4sim.launch.frontend.expose import expose_action, expose_substitution
from ar4sim.launch.frontend.parser import Parser
from ar4sim.launch.frontend.registry import FrontendRegistry, default_registry

__all__ = [
    "Entity",
    "FrontendRegistry",
    "Parser",
    "default_registry",
    "expose_action",
    "expose_substitution",
]
