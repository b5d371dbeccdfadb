"""The front-end Parser: loads a markup file into an Entity tree and builds actions from it.

`Parser.load(file)` picks the front-end (XML, YAML) by the file's name and falls back to trying
each; it returns the root entity and that front-end's parser, whose `parse_description` builds
the LaunchDescription. ar4sim's XML and YAML parsers are built in; further ones, and launch
extensions that expose more tags, come from the entry point groups ROS 2 uses
(`launch.frontend.parser`, `launch.frontend.launch_extension`).
"""

from __future__ import annotations

import importlib.metadata as importlib_metadata
import io
import itertools
import os
import traceback
import warnings
from typing import IO, TYPE_CHECKING, Any, ClassVar

from ar4sim.launch.errors import InvalidFrontendLaunchFileError, LaunchFileNotFoundError
from ar4sim.launch.frontend.entity import Entity
from ar4sim.launch.frontend.errors import UnknownEntityError, list_errors
from ar4sim.launch.frontend.expose import instantiate_action
from ar4sim.launch.frontend.parse_substitution import (
    import_builtins,
    parse_if_substitutions,
    parse_substitution,
    replace_escaped_characters,
)

if TYPE_CHECKING:
    from ar4sim.launch.condition import Condition
    from ar4sim.launch.launch_description import LaunchDescription
    from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
    from ar4sim.launch.substitution import Substitution

__all__ = ["InvalidFrontendLaunchFileError", "Parser", "importlib_metadata"]


def _entry_points(group: str) -> list[Any]:
    """Return the entry points of `group` (older importlib.metadata answers with a dict)."""
    found = importlib_metadata.entry_points()
    if hasattr(found, "select"):
        return list(found.select(group=group))
    return list(found.get(group, []))


def read_text(path: str) -> str:
    """Return the text of the launch file at `path`; a file that is not UTF-8 is an error.

    The error names the line of the first byte that is not UTF-8, as a parse error would.
    """
    with open(path, "rb") as handle:
        data = handle.read()
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise InvalidFrontendLaunchFileError(
            f"{path}:{line}: not UTF-8 text: byte 0x{data[exc.start]:02x} cannot be read "
            "(save the file as UTF-8)"
        ) from exc


def read_source(file: Any) -> tuple[str, str]:
    """Return (text, name for errors) of a launch file given as a path or an open text file."""
    if hasattr(file, "read"):
        name = str(getattr(file, "name", "") or "<stream>")
        try:
            return file.read(), name
        except UnicodeDecodeError as exc:
            raise InvalidFrontendLaunchFileError(
                f"{name}: not UTF-8 text: {exc.reason} (save the file as UTF-8)"
            ) from exc
    path = os.fsdecode(file)
    return read_text(path), path


class Parser:
    """Builds actions and substitutions from entities; subclasses know one markup language.

    A subclass implements `load` and `get_file_extensions`; the rest is shared.
    """

    extensions_loaded: ClassVar[bool] = False
    frontend_parsers: ClassVar[dict[str, type[Parser]] | None] = None

    # -- extensions ----------------------------------------------------------------------------
    @classmethod
    def load_launch_extensions(cls) -> None:
        """Import ar4sim's tags and each installed launch extension (once); warn on failures."""
        import_builtins()
        if Parser.extensions_loaded:
            return
        for entry_point in _entry_points("launch.frontend.launch_extension"):
            try:
                entry_point.load()
            except Exception:
                warnings.warn(
                    f"Failed to load the launch extension: {entry_point.name}\n"
                    f"{traceback.format_exc()}",
                    stacklevel=1,  # recorded against this module, as ROS 2's is
                )
        Parser.extensions_loaded = True

    @classmethod
    def load_parser_implementations(cls) -> None:
        """Find the front-ends: ar4sim's XML and YAML, then installed ones; warn on failures."""
        if Parser.frontend_parsers is not None:
            return
        from ar4sim.launch.frontend.xml_loader import XmlParser
        from ar4sim.launch.frontend.yaml_loader import YamlParser

        parsers: dict[str, type[Parser]] = {}
        for entry_point in _entry_points("launch.frontend.parser"):
            try:
                parsers[entry_point.name] = entry_point.load()
            except Exception:
                warnings.warn(
                    f"Failed to load the parser extension: {entry_point.name}\n"
                    f"{traceback.format_exc()}",
                    stacklevel=1,  # recorded against this module, as ROS 2's is
                )
        # ar4sim answers XML and YAML itself, whatever else is installed under those names.
        parsers.update(xml=XmlParser, yaml=YamlParser)
        Parser.frontend_parsers = dict(sorted(parsers.items()))

    @classmethod
    def _parsers(cls) -> dict[str, type[Parser]]:
        cls.load_parser_implementations()
        assert Parser.frontend_parsers is not None
        return Parser.frontend_parsers

    # -- building ------------------------------------------------------------------------------
    def parse_action(self, entity: Entity) -> LaunchDescriptionEntity:
        """Build the action for `entity`; raise on an unknown tag or an attribute nobody read."""
        self.load_launch_extensions()
        action = instantiate_action(entity, self)
        location = getattr(entity, "location", None)
        if location is not None and hasattr(action, "source_location"):
            action.source_location = location
        return action

    def parse_substitution(self, value: str, location: str | None = None) -> list[Substitution]:
        """Return the substitutions in `value` (`$(var x)/y` and so on)."""
        return parse_substitution(value, location)

    def parse_if_substitutions(self, value: Any) -> Any:
        """Return `value` with its text parsed into substitutions where it holds any."""
        return parse_if_substitutions(value)

    def escape_characters(self, value: str) -> str:
        """Return `value` with backslash escapes replaced by the characters they escape."""
        return replace_escaped_characters(value)

    def parse_description(self, entity: Entity) -> LaunchDescription:
        """Build the LaunchDescription of a `<launch>` root element."""
        from ar4sim.launch.launch_description import LaunchDescription

        if entity.type_name != "launch":
            raise UnknownEntityError(
                f"{entity.location}: the root element must be <launch>, not "
                f"<{entity.type_name}> (Expected 'launch' as root tag)"
            )
        entity.get_attr("version", optional=True)
        deprecated = entity.get_attr("deprecated", optional=True)
        actions = [self.parse_action(child) for child in entity.children]
        entity.assert_entity_completely_parsed()
        return LaunchDescription(actions, deprecated_reason=deprecated)

    # -- ar4sim's helpers for parse methods ----------------------------------------------------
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
        """Return a value attribute as written: text becomes substitutions, YAML values stay.

        Unlike `parse_if_substitutions`, every text (in lists too) becomes substitutions, so
        that a parameter given as text keeps that text for the node to read.
        """
        raw = entity.raw_attr(name, optional=optional)
        return self._substitutions_in(raw, entity.location)

    def _substitutions_in(self, raw: Any, location: str) -> Any:
        if isinstance(raw, str):
            return self.parse_substitution(raw, location)
        if isinstance(raw, list):
            return [self._substitutions_in(item, location) for item in raw]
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

    # -- front-ends and file names -------------------------------------------------------------
    @classmethod
    def get_available_extensions(cls) -> list[str]:
        """Return the names of the front-ends (`xml`, `yaml`, and any installed)."""
        return list(cls._parsers())

    @classmethod
    def is_extension_valid(cls, extension: str) -> bool:
        """Return whether a front-end is named `extension` (deprecated upstream, as here)."""
        warnings.warn(
            "Parser.is_extension_valid is deprecated, use Parser.is_filename_valid instead",
            stacklevel=2,
        )
        return extension in cls._parsers()

    @classmethod
    def get_parser_from_extension(cls, extension: str) -> type[Parser]:
        """Return the front-end named `extension` (deprecated upstream, as here)."""
        warnings.warn(
            "Parser.get_parser_from_extension is deprecated, "
            "use Parser.get_parsers_from_filename instead",
            stacklevel=2,
        )
        parsers = cls._parsers()
        if extension not in parsers:
            raise RuntimeError(
                f"Not recognized frontend implementation '{extension}'; valid: {', '.join(parsers)}"
            )
        return parsers[extension]

    @classmethod
    def may_parse(cls, filename: str) -> bool:
        """Return whether `filename` ends in one of this front-end's extensions."""
        return any(filename.endswith("." + ext) for ext in cls.get_file_extensions())

    @classmethod
    def is_filename_valid(cls, filename: str) -> bool:
        """Return whether any front-end may parse `filename`."""
        return any(parser.may_parse(filename) for parser in cls._parsers().values())

    @classmethod
    def get_parsers_from_filename(cls, filename: str) -> list[type[Parser]]:
        """Return the front-ends that may parse `filename`, by its extension."""
        return [parser for parser in cls._parsers().values() if parser.may_parse(filename)]

    @classmethod
    def get_file_extensions_from_parsers(cls) -> set[str]:
        """Return every file extension some front-end knows."""
        return set(
            itertools.chain.from_iterable(
                parser.get_file_extensions() for parser in cls._parsers().values()
            )
        )

    @classmethod
    def get_file_extensions(cls) -> set[str]:
        """Return the file extensions this front-end knows (none for the generic parser)."""
        return set()

    @classmethod
    def load(cls, file: str | bytes | os.PathLike[str] | IO[str]) -> tuple[Entity, Parser]:
        """Return (root entity, parser) for a markup launch file (a path or an open file).

        The front-ends that know the file's extension are tried first, then the others; when
        none can read it, the error lists what each one said.
        """
        parsers = cls._parsers()
        if isinstance(file, (str, bytes, os.PathLike)):
            path = os.fsdecode(file)
            if not os.path.isfile(path):
                raise LaunchFileNotFoundError(f"launch file not found: {path}")
            # Read once (a file that is not UTF-8 is refused here, with its line); each
            # front-end tried reads the same text, by its file's name.
            handle = io.StringIO(read_text(path))
            handle.name = path
            return cls._load_from(handle, parsers)
        return cls._load_from(file, parsers)

    @classmethod
    def _load_from(cls, handle: IO[str], parsers: dict[str, type[Parser]]) -> tuple[Entity, Parser]:
        filename = str(getattr(handle, "name", ""))
        likely = cls.get_parsers_from_filename(filename)
        order = likely + [parser for parser in parsers.values() if parser not in likely]
        errors: list[Exception] = []
        for implementation in order:
            try:
                return implementation.load(handle)
            except Exception as exc:
                errors.append(exc)
                handle.seek(0)
        if len(likely) == 1 and isinstance(errors[0], InvalidFrontendLaunchFileError):
            # The file's name says its language, and that front-end says where it is wrong:
            # that one line is the answer (the others could never have read it either).
            raise errors[0]
        extension = os.path.splitext(filename)[1][1:] if likely else ""
        error = InvalidFrontendLaunchFileError(
            f"{filename or '<stream>'}: no front-end can read it"
            f"{f' as [{extension}]' if extension else ''}; they said:\n{list_errors(errors)}"
        )
        raise error from (errors[0] if errors else None)
