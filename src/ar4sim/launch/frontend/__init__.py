"""The markup front-ends (XML, YAML): entities, the parser, and the tag decorators.

A class becomes available to markup files by decorating it with `expose_action(tag)` or
`expose_substitution(name)` and giving it a `parse` classmethod, as in ROS 2. Load a file with
`Parser.load(path_or_file)`, which returns the root entity and the parser to build it with:
`parser.parse_description(root)`.
"""

from ar4sim.launch.errors import InvalidFrontendLaunchFileError
from ar4sim.launch.frontend import type_utils
from ar4sim.launch.frontend.entity import Entity
from ar4sim.launch.frontend.expose import expose_action, expose_substitution
from ar4sim.launch.frontend.parser import Parser

__all__ = [
    "Entity",
    "InvalidFrontendLaunchFileError",
    "Parser",
    "expose_action",
    "expose_substitution",
    "type_utils",
]
