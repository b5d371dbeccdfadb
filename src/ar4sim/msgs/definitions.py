"""Interface definition files (.msg, .srv, .action) turned into message types rosbags can register.

A service ``pkg/srv/X`` becomes the message types ``X_Request``, ``X_Response`` and ``X_Event``;
an action ``pkg/action/X`` becomes ``X_Goal``, ``X_Result``, ``X_Feedback``, the request and
response of ``X_SendGoal`` and ``X_GetResult`` (and their events) and ``X_FeedbackMessage``,
laid out as rosidl lays them out.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rosbags.interfaces import Nodetype
from rosbags.typesys.base import TypesysError, make_typesdict
from rosbags.typesys.msg import MSGParser

from .errors import DefinitionError, FieldError
from .names import KINDS
from .values import base_value, describe

#: Where the interfaces this package adds to the rosbags store live.
INTERFACES_DIR = Path(__file__).resolve().parent / "interfaces"

_SEPARATOR = "---"
_SECTIONS = {
    "msg": ("",),
    "srv": ("_Request", "_Response"),
    "action": ("_Goal", "_Result", "_Feedback"),
}

_UUID = (Nodetype.NAME, "unique_identifier_msgs/msg/UUID")
_TIME = (Nodetype.NAME, "builtin_interfaces/msg/Time")
_EVENT_INFO = (Nodetype.NAME, "service_msgs/msg/ServiceEventInfo")


@dataclass(frozen=True)
class InterfaceFile:
    """One definition file: its type name, kind and text."""

    name: str
    kind: str
    text: str
    origin: str


@dataclass
class ParsedInterfaces:
    """Message types to register, and what the store needs to know about them."""

    typesdict: dict[str, Any] = field(default_factory=dict)
    #: Field defaults written in the files, ``{type: {field: value}}``.
    defaults: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: ``{service: (request, response, event)}``.
    services: dict[str, tuple[str, str, str]] = field(default_factory=dict)
    #: ``{action: (goal, result, feedback, send_goal, get_result, feedback_message)}``.
    actions: dict[str, tuple[str, str, str, str, str, str]] = field(default_factory=dict)
    #: Source text of every file-defined type and of each section of a .srv/.action.
    texts: dict[str, str] = field(default_factory=dict)
    #: The file each type comes from, for error messages.
    origins: dict[str, str] = field(default_factory=dict)


def interface_paths(root: Path) -> list[tuple[str, Path]]:
    """Return ``(kind, path)`` of every ``<pkg>/<kind>/<Name>.<kind>`` under ``root``, sorted.

    The paths ``root.glob("*/<kind>/*.<kind>")`` gives, kind by kind; listed with scandir, as
    the store cache lists them on every start-up and glob costs several times as much.
    """
    if not root.is_dir():
        raise DefinitionError(
            f"interface folder {root} does not exist; it should hold <package>/msg/<Name>.msg, "
            f"<package>/srv/<Name>.srv and <package>/action/<Name>.action files"
        )
    with os.scandir(root) as entries:
        packages = [entry.path for entry in entries if _is_dir(entry)]
    return package_interface_paths(packages)


def package_interface_paths(packages: Iterable[str | Path]) -> list[tuple[str, Path]]:
    """Return ``(kind, path)`` of every ``<kind>/<Name>.<kind>`` in the package folders, sorted.

    Kind by kind, as :func:`interface_paths` orders them; a package folder without such
    files (or that is missing) adds none.
    """
    folders = [os.fspath(package) for package in packages]
    found: list[tuple[str, Path]] = []
    for kind in KINDS:
        paths: list[Path] = []
        for package in folders:
            try:
                files = os.scandir(os.path.join(package, kind))
            except OSError:  # no such folder, or not a folder: glob skips it too
                continue
            with files:
                paths.extend(Path(f.path) for f in files if f.name.endswith(f".{kind}"))
        found.extend((kind, path) for path in sorted(paths))
    return found


def _is_dir(entry: os.DirEntry[str]) -> bool:
    """Tell whether a folder entry is a folder, following links (as glob does)."""
    try:
        return entry.is_dir()
    except OSError:
        return False


def find_interfaces(root: Path) -> list[InterfaceFile]:
    """Return every ``<pkg>/{msg,srv,action}/<Name>.<kind>`` file under ``root``, sorted."""
    return read_interfaces(interface_paths(root))


def read_interfaces(paths: Iterable[tuple[str, Path]]) -> list[InterfaceFile]:
    """Return the definition file of each ``(kind, path)``, named by its package folder."""
    found = []
    for kind, path in paths:
        name = f"{path.parent.parent.name}/{kind}/{path.stem}"
        found.append(InterfaceFile(name, kind, path.read_text(encoding="utf-8"), str(path)))
    return found


def split_sections(text: str, count: int, origin: str) -> list[str]:
    """Split a definition at its ``---`` lines into exactly ``count`` sections."""
    sections: list[list[str]] = [[]]
    for line in text.splitlines():
        if line.strip() == _SEPARATOR:
            sections.append([])
        else:
            sections[-1].append(line)
    if len(sections) != count:
        raise DefinitionError(
            f"{origin}: expected {count} section(s) separated by '---' lines, found {len(sections)}"
        )
    return ["\n".join(lines) + "\n" for lines in sections]


def _parse_section(text: str, name: str, origin: str) -> tuple[Any, dict[str, Any]]:
    """Parse one message section as type ``name``; return its (constants, fields) and defaults."""
    pkg, _, base = name.split("/")
    # rosbags files a parsed type under pkg/msg/...; parse it there (so bare nested names resolve
    # to the package's msg folder) and move it to its real name afterwards.
    parsed_as = f"{pkg}/msg/{base}"
    try:
        messages = MSGParser(f"MSG: {parsed_as}\n{text}").specification()
    except TypesysError as exc:
        raise DefinitionError(f"{origin}: cannot parse {name}: {exc}") from exc
    (message,) = messages
    definition = make_typesdict(messages)[parsed_as]
    descs = dict(definition[1])
    defaults = {f.name: f.value for f in message.fields if f.value is not None}
    for fname, value in defaults.items():
        try:
            _check_default(descs[fname], value, fname, name)
        except FieldError as exc:
            raise DefinitionError(f"{origin}: bad default value: {exc}") from exc
    return definition, defaults


def _check_default(desc: Any, value: Any, path: str, owner: str) -> None:
    """Check that a default written in a definition fits its field's type."""
    if desc[0] == Nodetype.BASE:
        base_value(value, desc[1][0], desc[1][1], path, owner)
        return
    if desc[0] == Nodetype.NAME or desc[1][0][0] == Nodetype.NAME:
        raise FieldError(path, owner, "only fields of primitive types can have defaults")
    if not isinstance(value, list):
        raise FieldError(path, owner, f"expected a list like [1, 2], got {describe(value)}")
    (_, (base, bound)), _ = desc[1]
    for i, item in enumerate(value):
        base_value(item, base, bound, f"{path}[{i}]", owner)


def _event_fields(request: str, response: str) -> list[tuple[str, Any]]:
    """Return the fields of a service event type (service introspection)."""
    return [
        ("info", _EVENT_INFO),
        ("request", (Nodetype.SEQUENCE, ((Nodetype.NAME, request), 1))),
        ("response", (Nodetype.SEQUENCE, ((Nodetype.NAME, response), 1))),
    ]


def _add_service(
    parsed: ParsedInterfaces,
    name: str,
    request: tuple[Any, Any],
    response: tuple[Any, Any],
) -> None:
    """Add a service's request, response and event types under ``name``."""
    req, res, event = f"{name}_Request", f"{name}_Response", f"{name}_Event"
    parsed.typesdict[req] = request
    parsed.typesdict[res] = response
    parsed.typesdict[event] = ([], _event_fields(req, res))
    parsed.services[name] = (req, res, event)


def parse_interfaces(files: Iterable[InterfaceFile]) -> ParsedInterfaces:
    """Parse definition files into message types, services and actions."""
    parsed = ParsedInterfaces()
    for item in files:
        if item.name in parsed.origins:
            raise DefinitionError(
                f"{item.name} is defined twice: in {parsed.origins[item.name]} and {item.origin}"
            )
        sections = split_sections(item.text, len(_SECTIONS[item.kind]), item.origin)
        definitions = []
        for suffix, text in zip(_SECTIONS[item.kind], sections, strict=True):
            type_name = item.name + suffix
            definition, defaults = _parse_section(text, type_name, item.origin)
            if defaults:
                parsed.defaults[type_name] = defaults
            parsed.texts[type_name] = text
            parsed.origins[type_name] = item.origin
            definitions.append(definition)
            if item.kind != "srv":
                parsed.typesdict[type_name] = definition
        parsed.texts[item.name] = item.text
        parsed.origins[item.name] = item.origin
        if item.kind == "srv":
            _add_service(parsed, item.name, definitions[0], definitions[1])
        elif item.kind == "action":
            _add_action(parsed, item.name)
    return parsed


def _add_action(parsed: ParsedInterfaces, name: str) -> None:
    """Add the services and feedback message type rosidl derives from an action."""
    goal, result, feedback = f"{name}_Goal", f"{name}_Result", f"{name}_Feedback"
    _add_service(
        parsed,
        f"{name}_SendGoal",
        ([], [("goal_id", _UUID), ("goal", (Nodetype.NAME, goal))]),
        ([], [("accepted", (Nodetype.BASE, ("bool", 0))), ("stamp", _TIME)]),
    )
    _add_service(
        parsed,
        f"{name}_GetResult",
        ([], [("goal_id", _UUID)]),
        ([], [("status", (Nodetype.BASE, ("int8", 0))), ("result", (Nodetype.NAME, result))]),
    )
    feedback_message = f"{name}_FeedbackMessage"
    parsed.typesdict[feedback_message] = (
        [],
        [("goal_id", _UUID), ("feedback", (Nodetype.NAME, feedback))],
    )
    parsed.actions[name] = (
        goal,
        result,
        feedback,
        f"{name}_SendGoal",
        f"{name}_GetResult",
        feedback_message,
    )


def nested_names(desc: Any) -> list[str]:
    """Return the message type a field descriptor refers to, as a list of zero or one name."""
    if desc[0] == Nodetype.NAME:
        return [desc[1]]
    if desc[0] in (Nodetype.ARRAY, Nodetype.SEQUENCE) and desc[1][0][0] == Nodetype.NAME:
        return [desc[1][0][1]]
    return []


def check_references(parsed: ParsedInterfaces, known: Iterable[str]) -> None:
    """Raise DefinitionError for a field whose type is neither known nor defined here."""
    names = set(known) | set(parsed.typesdict)
    for type_name, (_, fields) in parsed.typesdict.items():
        for fname, desc in fields:
            for ref in nested_names(desc):
                if ref not in names:
                    origin = parsed.origins.get(type_name.rsplit("_", 1)[0], "")
                    origin = parsed.origins.get(type_name, origin)
                    raise DefinitionError(
                        f"{origin}: field {fname!r} of {type_name} has unknown type {ref!r}"
                    )
