"""The type store: every ROS 2 Jazzy interface the system uses, with CDR, hashes and wire names.

It is the rosbags ROS 2 Jazzy store plus the interfaces rosbags lacks, which live as .msg, .srv
and .action files under ``interfaces/`` and are parsed and registered when the store is built
(or read back from the cache, ``cache.py``, when nothing changed since). The default store also
holds the interfaces of users' packages on ``AMENT_PREFIX_PATH`` (``share/<pkg>/msg`` and so on)
whose package the store does not already have.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import os
import sys
import threading
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.interfaces import Nodetype
from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.base import TypesysError, normalize_fieldname
from rosbags.typesys.store import Typestore

from . import hashing
from .cache import StoreCache, StoreData
from .classes import make_class
from .definitions import (
    INTERFACES_DIR,
    ParsedInterfaces,
    check_references,
    find_interfaces,
    package_interface_paths,
    parse_interfaces,
    read_interfaces,
)
from .descriptors import ActionType, ServiceType
from .errors import (
    DefinitionError,
    DeserializationError,
    FieldError,
    SerializationError,
    UnknownTypeError,
)
from .interface_text import render_definition, render_schema
from .lazy import LazyMapping
from .makers import Maker, SlowPath, array_check, compile_maker
from .names import KINDS, dds_type_name, split_name
from .values import base_value

#: numpy dtype of each numeric base type, used for arrays and sequences.
NUMPY_DTYPES: Mapping[str, Any] = {
    "bool": np.bool_,
    "byte": np.uint8,
    "char": np.uint8,
    "octet": np.uint8,
    "int8": np.int8,
    "uint8": np.uint8,
    "int16": np.int16,
    "uint16": np.uint16,
    "int32": np.int32,
    "uint32": np.uint32,
    "int64": np.int64,
    "uint64": np.uint64,
    "float32": np.float32,
    "float64": np.float64,
}

# Defaults written in upstream Jazzy .msg files of types the rosbags store ships, spelt as there;
# rosbags keeps no field defaults, and these are the only ones in those packages that are not
# the type's zero.
_STORE_DEFAULTS: Mapping[str, Mapping[str, Any]] = {
    "geometry_msgs/msg/Quaternion": {"x": 0, "y": 0, "z": 0, "w": 1},
    "sensor_msgs/msg/NavSatStatus": {"status": -2},
}

_CANCEL_GOAL = "action_msgs/srv/CancelGoal"
_GOAL_STATUS_ARRAY = "action_msgs/msg/GoalStatusArray"
# Unknown-name suggestions: how many, and how alike they must be.
_SUGGESTIONS = 3
_SUGGESTION_CUTOFF = 0.6
# A CDR payload may end with up to this much alignment padding after its last field.
_MAX_TRAILING_PADDING = 3
_HEADER_LE = b"\x00\x01"
_HEADER_BE = b"\x00\x00"


@dataclasses.dataclass(frozen=True)
class _FieldPlan:
    """How to make one field's default: a constant, or (``fresh``) a factory called each time."""

    key: str
    desc: Any
    fresh: bool
    default: Any


def _repeat(value: Any, count: int) -> list[Any]:
    """Return a list of ``count`` copies of an immutable value."""
    return [value] * count


def _base_default(base: str) -> Any:
    """Return the ROS default of a base type: 0, 0.0, False or ''."""
    if base in ("string", "wstring"):
        return ""
    if base == "bool":
        return False
    if base.startswith("float"):
        return 0.0
    return 0


class TypeStore:
    """Message, service and action types by name; build one with :func:`default_store`.

    The store does not change once built. Every method takes full type names
    (``std_msgs/msg/String``); :meth:`resolve_name` also accepts ``std_msgs/String``.
    """

    def __init__(self, extra_dirs: Sequence[Path] = (), packages: Sequence[Path] = ()) -> None:
        """Build the Jazzy store, add the bundled interfaces and those under ``extra_dirs``.

        ``extra_dirs`` hold ``<pkg>/msg/<Name>.msg`` (and srv, action) files; ``packages`` are
        package folders themselves (``share/<pkg>``, holding ``msg/<Name>.msg`` …).
        """
        roots = [INTERFACES_DIR, *(Path(folder) for folder in extra_dirs)]
        package_dirs = [Path(folder) for folder in packages]
        cache = StoreCache(roots, packages=package_dirs)
        data = cache.load()
        if data is None:
            data = self._compute(roots, package_dirs)
            cache.save(data)
        # The definitions as written, for hashes, field lists and text; rosbags gets its own
        # copy with unsigned bytes. Message classes and service and action descriptors are made
        # on first use: making them all was most of a build, and a command uses a handful.
        self._definitions: dict[str, tuple[Any, Any]] = data.definitions
        self._rb = Typestore()
        self._rb.fielddefs.update(self._definitions)
        self._rb.types = LazyMapping(  # type: ignore[assignment]
            self._definitions, functools.partial(make_class, self._definitions)
        )
        self._use_unsigned_bytes()
        self._plans: dict[str, tuple[_FieldPlan, ...]] = {}
        self._makers: dict[str, Maker | None] = {}
        self._bound_checks: dict[str, _BoundCheck | None] = {}
        self._texts = data.texts
        self._defaults: dict[str, Mapping[str, Any]] = data.defaults
        self._kinds = data.kinds
        self._composites = data.composites
        self._listed = tuple(sorted(n for n, k in self._kinds.items() if split_name(n).kind == k))
        self._hashes = data.hashes
        self._service_parts = data.services
        self._action_parts = data.actions
        self._services: Mapping[str, ServiceType] = LazyMapping(data.services, self._service_of)
        self._actions: Mapping[str, ActionType] = LazyMapping(data.actions, self._action_of)

    def _compute(self, roots: Sequence[Path], packages: Sequence[Path] = ()) -> StoreData:
        """Return what a store of the interfaces under ``roots`` and in ``packages`` holds."""
        rb = get_typestore(Stores.ROS2_JAZZY)
        files = [item for root in roots for item in find_interfaces(root)]
        files += read_interfaces(package_interface_paths(packages))
        parsed = parse_interfaces(files)
        check_references(parsed, rb.fielddefs)
        try:
            rb.register(parsed.typesdict)
        except TypesysError as exc:
            raise DefinitionError(f"cannot register interface types: {exc}") from exc
        # The hashes read these two through _struct_fields.
        self._definitions = dict(rb.fielddefs)
        self._composites = self._collect_composites(parsed)
        kinds = self._collect_kinds(parsed)
        return StoreData(
            definitions=self._definitions,
            texts=dict(parsed.texts),
            defaults={**_STORE_DEFAULTS, **parsed.defaults},
            services=dict(parsed.services),
            actions=dict(parsed.actions),
            kinds=kinds,
            composites=self._composites,
            hashes={name: self._compute_hash(name) for name in kinds},
        )

    @property
    def rosbags_typestore(self) -> Any:
        """Return the rosbags Typestore underneath, for rosbags' own bag readers and writers.

        It holds every type of this store; register nothing into it, or this store and it
        would disagree.
        """
        return self._rb

    # -- building ---------------------------------------------------------------------------

    def _use_unsigned_bytes(self) -> None:
        """Make rosbags read and write ``byte`` as uint8, as ROS 2 does.

        rosbags keeps the ROS 1 meaning (int8), so a byte of 200 would come back as -56. The
        wire layout is the same; only the Python values differ.
        """
        for name, (consts, fields) in self._definitions.items():
            if any(_is_byte(desc) for _, desc in fields):
                unsigned = [(f, _unsigned(desc) if _is_byte(desc) else desc) for f, desc in fields]
                self._rb.fielddefs[name] = (consts, unsigned)

    def _collect_kinds(self, parsed: ParsedInterfaces) -> dict[str, str]:
        """Return the kind of every known name: messages, services and actions."""
        kinds = {name: "msg" for name in self._definitions}
        kinds.update({name: "srv" for name in parsed.services})
        kinds.update({name: "action" for name in parsed.actions})
        return kinds

    def _collect_composites(self, parsed: ParsedInterfaces) -> dict[str, list[hashing.FieldSpec]]:
        """Return the members rosidl hashes for service and action types."""
        composites: dict[str, list[hashing.FieldSpec]] = {}
        for name, (req, res, event) in parsed.services.items():
            composites[name] = [
                ("request_message", (Nodetype.NAME, req)),
                ("response_message", (Nodetype.NAME, res)),
                ("event_message", (Nodetype.NAME, event)),
            ]
        members = ("goal", "result", "feedback", "send_goal_service", "get_result_service")
        for name, parts in parsed.actions.items():
            composites[name] = [
                (member, (Nodetype.NAME, part))
                for member, part in zip((*members, "feedback_message"), parts, strict=True)
            ]
        return composites

    def _raw_fields(self, name: str) -> Sequence[tuple[str, Any]]:
        """Return a message type's rosbags field list, placeholder member included."""
        fields: Sequence[tuple[str, Any]] = self._definitions[name][1]
        return fields

    def _struct_fields(self, name: str) -> Sequence[hashing.FieldSpec]:
        """Return the members of a message, service or action type, for hashing."""
        if name in self._composites:
            return self._composites[name]
        if name not in self._definitions:
            raise DefinitionError(f"no definition of type {name!r}")
        return self._raw_fields(name)

    def _compute_hash(self, name: str) -> str:
        """Return the RIHS01 hash of ``name``."""
        return hashing.rihs01(hashing.type_description(name, self._struct_fields))

    def _service_of(self, name: str) -> ServiceType:
        """Return the descriptor of service ``name``, from its parts' names."""
        return self._make_service(name, *self._service_parts[name])

    def _action_of(self, name: str) -> ActionType:
        """Return the descriptor of action ``name``, from its parts' names."""
        return self._make_action(name, *self._action_parts[name])

    def _make_service(self, name: str, request: str, response: str, event: str) -> ServiceType:
        """Return the descriptor of service ``name``."""
        return ServiceType(
            name=name,
            request=request,
            response=response,
            type_hash=self._hashes[name],
            dds_type_name=dds_type_name(name),
            event=event,
            request_class=self._rb.types[request],
            response_class=self._rb.types[response],
        )

    def _make_action(
        self,
        name: str,
        goal: str,
        result: str,
        feedback: str,
        send_goal: str,
        get_result: str,
        feedback_message: str,
    ) -> ActionType:
        """Return the descriptor of action ``name``."""
        return ActionType(
            name=name,
            goal=goal,
            result=result,
            feedback=feedback,
            send_goal=self._services[send_goal],
            get_result=self._services[get_result],
            feedback_message=feedback_message,
            feedback_message_hash=self._hashes[feedback_message],
            feedback_message_dds_type_name=dds_type_name(feedback_message),
            cancel_goal=self._services[_CANCEL_GOAL],
            status=_GOAL_STATUS_ARRAY,
            status_hash=self._hashes[_GOAL_STATUS_ARRAY],
            status_dds_type_name=dds_type_name(_GOAL_STATUS_ARRAY),
            type_hash=self._hashes[name],
        )

    # -- names ------------------------------------------------------------------------------

    def _unknown(self, name: str, detail: str = "") -> UnknownTypeError:
        """Return the error for an unknown name, with the closest known names."""
        close = difflib.get_close_matches(
            name, self._kinds, n=_SUGGESTIONS, cutoff=_SUGGESTION_CUTOFF
        )
        if not close and "/" in name:
            base = name.rsplit("/", 1)[-1].lower()
            close = [n for n in self._listed if n.rsplit("/", 1)[-1].lower() == base]
        return UnknownTypeError(name, tuple(close[:_SUGGESTIONS]), detail)

    def resolve_name(self, name: str) -> str:
        """Return the full name of ``name``, accepting the ``pkg/Name`` shorthand of the ros2 CLI.

        The shorthand is tried as a message, then a service, then an action.
        """
        if name in self._kinds:
            return name
        parts = name.split("/")
        if len(parts) == 2 and all(parts):
            for kind in KINDS:
                full = f"{parts[0]}/{kind}/{parts[1]}"
                if full in self._kinds:
                    return full
        raise self._unknown(name)

    def kind(self, name: str) -> str:
        """Return what ``name`` denotes: ``"msg"``, ``"srv"`` or ``"action"``.

        Request, response, goal, result and feedback types are messages (``"msg"``); the
        send-goal and get-result parts of an action are services (``"srv"``).
        """
        try:
            return self._kinds[name]
        except KeyError:
            raise self._unknown(name) from None

    def names(self, kind: str | None = None, *, derived: bool = False) -> tuple[str, ...]:
        """Return the interfaces ``ros2 interface list`` would show, optionally of one kind.

        With ``derived``, also the types made from services and actions (``X_Request``,
        ``X_Goal``, ``X_SendGoal``, ...), each under the kind :meth:`kind` gives it.
        """
        if kind is not None and kind not in KINDS:
            raise ValueError(f"kind must be one of {', '.join(KINDS)} or None, not {kind!r}")
        pool = tuple(sorted(self._kinds)) if derived else self._listed
        if kind is None:
            return pool
        return tuple(n for n in pool if self._kinds[n] == kind)

    def __contains__(self, name: object) -> bool:
        return name in self._kinds

    def dds_type_name(self, name: str) -> str:
        """Return the DDS type name in rmw keys: ``std_msgs::msg::dds_::String_``.

        A service's name is also the name of its request and response on the wire.
        """
        self.kind(name)
        return dds_type_name(name)

    def type_hash(self, name: str) -> str:
        """Return the RIHS01 type hash of a message, service or action type."""
        try:
            return self._hashes[name]
        except KeyError:
            raise self._unknown(name) from None

    def type_description(self, name: str) -> Any:
        """Return the ``type_description_interfaces/msg/TypeDescription`` of a type.

        It is what a node's ``~/get_type_description`` service answers: the type and every
        type it uses, as hashed, with the default values the definitions write.
        """
        self.kind(name)
        description = hashing.type_description(name, self._struct_fields)
        return self.new(
            "type_description_interfaces/msg/TypeDescription",
            type_description=self._individual(description["type_description"]),
            referenced_type_descriptions=[
                self._individual(d) for d in description["referenced_type_descriptions"]
            ],
        )

    def _individual(self, description: Mapping[str, Any]) -> Any:
        """Return an IndividualTypeDescription message from its hashed mapping."""
        type_name = description["type_name"]
        defaults = self._defaults.get(type_name, {})
        descs = dict(self._struct_fields(type_name))
        fields = []
        for item in description["fields"]:
            default = ""
            if item["name"] in defaults:
                default = str(_written_default(descs[item["name"]], defaults[item["name"]]))
            fields.append(
                self.new(
                    "type_description_interfaces/msg/Field",
                    name=item["name"],
                    type=self.new("type_description_interfaces/msg/FieldType", **item["type"]),
                    default_value=default,
                )
            )
        return self.new(
            "type_description_interfaces/msg/IndividualTypeDescription",
            type_name=type_name,
            fields=fields,
        )

    def type_sources(self, name: str) -> list[Any]:
        """Return the ``TypeSource`` messages of a type and every type it uses.

        Types made from a service or action have encoding ``implicit`` and no text, as rosidl
        has them; types of the rosbags store carry text written from their fields.
        """
        self.kind(name)
        description = hashing.type_description(name, self._struct_fields)
        names = [name] + [d["type_name"] for d in description["referenced_type_descriptions"]]
        sources = []
        for type_name in names:
            kind = self._kinds[type_name]
            if split_name(type_name).kind != kind:
                encoding, text = "implicit", ""
            elif type_name in self._texts:
                encoding, text = kind, self._texts[type_name]
            else:
                encoding, text = "msg", self._definition_text(type_name)
            sources.append(
                self.new(
                    "type_description_interfaces/msg/TypeSource",
                    type_name=type_name,
                    encoding=encoding,
                    raw_file_contents=text,
                )
            )
        return sources

    # -- types ------------------------------------------------------------------------------

    def _message_name(self, name: str) -> str:
        """Check that ``name`` is a message type and return it."""
        kind = self._kinds.get(name)
        if kind == "msg":
            return name
        if kind is None:
            raise self._unknown(name)
        raise UnknownTypeError(
            name,
            detail=f"it is a {'service' if kind == 'srv' else 'action'}, not a message; "
            f"use {'service' if kind == 'srv' else 'action'}() for its message types",
        )

    def message(self, name: str) -> type:
        """Return the message class (a rosbags dataclass) of ``name``."""
        return self._rb.types[self._message_name(name)]

    def fields(self, name: str) -> tuple[tuple[str, Any], ...]:
        """Return ``(field name, rosbags descriptor)`` of each field of a message, in order.

        The placeholder member of an empty message is left out.
        """
        return tuple(
            (fname, desc)
            for fname, desc in self._raw_fields(self._message_name(name))
            if fname != hashing.EMPTY_MEMBER[0]
        )

    def constants(self, name: str) -> dict[str, Any]:
        """Return the constants a message type defines, ``{NAME: value}``."""
        consts = self._definitions[self._message_name(name)][0]
        return {cname: value for cname, _, value in consts}

    def service(self, name: str) -> ServiceType:
        """Return the descriptor of a service type (``pkg/srv/X`` or an action's part)."""
        try:
            return self._services[name]
        except KeyError:
            raise self._unknown(name, "not a service type") from None

    def action(self, name: str) -> ActionType:
        """Return the descriptor of an action type."""
        try:
            return self._actions[name]
        except KeyError:
            raise self._unknown(name, "not an action type") from None

    def definition(self, name: str) -> str:
        """Return the definition as ``ros2 interface show`` prints it, nested types expanded."""
        self.kind(name)
        return render_definition(name, self._definition_text, self._nested_exists)

    def schema_text(self, name: str) -> str:
        """Return the ``ros2msg`` complete definition rosbag2 stores in MCAP and db3 bags.

        The type's own text comes first, then each type it uses, once, after a line of 80 ``=``
        and a ``MSG: pkg/msg/Name`` line.
        """
        return render_schema(self._message_name(name), self._definition_text, self._nested_exists)

    def _nested_exists(self, name: str) -> bool:
        """Tell whether a nested type a definition names is known."""
        return name in self._definitions

    def _definition_text(self, name: str) -> str:
        """Return the source text of a type, or text written from its fields when none exists."""
        if name in self._texts:
            return self._texts[name]
        if name not in self._definitions and name in self._service_parts:
            # An action's own services (SendGoal, GetResult, CancelGoal) have no file: their
            # request and response, as a .srv file would hold them.
            request, response, _event = self._service_parts[name]
            return self._definition_text(request) + "---\n" + self._definition_text(response)
        consts, fields = self._definitions[name]
        package = split_name(name).package
        lines = [f"{ctype} {cname}={_literal(value)}" for cname, ctype, value in consts]
        defaults = self._defaults.get(name, {})
        for fname, desc in fields:
            if fname == hashing.EMPTY_MEMBER[0]:
                continue
            line = f"{_type_spelling(desc, package)} {fname}"
            if fname in defaults:
                line += f" {_literal(defaults[fname])}"
            lines.append(line)
        return "\n".join(lines) + "\n"

    # -- instances --------------------------------------------------------------------------

    def _default_maker(self, name: str, fname: str, desc: Any) -> tuple[bool, Any]:
        """Return ``(fresh, default)``: a constant default, or a factory of fresh ones."""
        written = self._defaults.get(name, {})
        if fname in written:
            value = _written_default(desc, written[fname])
            if isinstance(value, np.ndarray):
                return True, value.copy
            return False, value
        node = desc[0]
        if node == Nodetype.BASE:
            return False, _base_default(desc[1][0])
        if node == Nodetype.NAME:
            return True, functools.partial(self._build, desc[1])
        (inner_node, inner), size = desc[1]
        if inner_node == Nodetype.BASE and inner[0] in NUMPY_DTYPES:
            dtype = NUMPY_DTYPES[inner[0]]
            if node == Nodetype.ARRAY:
                return True, functools.partial(np.zeros, size, dtype)
            return True, functools.partial(np.empty, 0, dtype)
        if node == Nodetype.SEQUENCE:
            return True, list
        if inner_node == Nodetype.BASE:
            return True, functools.partial(_repeat, _base_default(inner[0]), size)
        return True, functools.partial(self._build_many, inner, size)

    def _plan(self, name: str) -> tuple[_FieldPlan, ...]:
        """Return how to build each field of message type ``name``, computed once."""
        plan = self._plans.get(name)
        if plan is None:
            plan = tuple(
                _FieldPlan(
                    normalize_fieldname(fname), desc, *self._default_maker(name, fname, desc)
                )
                for fname, desc in self._raw_fields(name)
            )
            # Same result whichever thread gets here first, so a race only repeats work.
            self._plans[name] = plan
        return plan

    def _build(self, name: str) -> Any:
        """Return a message of a known type with every field at its default."""
        maker = self._maker(name)
        if maker is not None:
            return maker()
        values = {p.key: p.default() if p.fresh else p.default for p in self._plan(name)}
        return self._rb.types[name](**values)

    def _maker(self, name: str) -> Maker | None:
        """Return the generated maker of message type ``name`` (compiled on first use)."""
        try:
            return self._makers[name]
        except KeyError:
            pass
        plan = self._plan(name)
        maker = compile_maker(
            self._rb.types[name],
            [(p.key, p.fresh, p.default, array_check(p.desc, NUMPY_DTYPES, _convert_array))
             for p in plan],
            hashing.EMPTY_MEMBER[0],
        )
        # Same maker whichever thread compiles first; a race only repeats work.
        self._makers[name] = maker
        return maker

    def __getstate__(self) -> dict[str, Any]:
        """Return the state to pickle: the generated makers stay behind (rebuilt on use)."""
        state = dict(self.__dict__)
        state["_makers"] = {}
        state["_bound_checks"] = {}
        return state

    def _build_many(self, name: str, count: int) -> list[Any]:
        """Return ``count`` default messages of type ``name``."""
        return [self._build(name) for _ in range(count)]

    def new(self, name: str, /, **fields: Any) -> Any:
        """Return a message of type ``name`` with ROS defaults, then ``fields`` set on it.

        Defaults are 0, 0.0, False, '', empty sequences, nested defaults, zero-filled fixed
        arrays and any default the definition writes (``Quaternion.w`` is 1.0). Numeric
        array values given as lists (or bytes, for uint8 arrays) become numpy arrays.
        """
        maker = self._makers.get(name)
        if maker is None:
            maker = self._maker(self._message_name(name))
        if maker is not None:
            try:
                return maker(**fields)
            except (TypeError, SlowPath):
                pass  # an unknown field or a value to convert: the planned path says which
        name = self._message_name(name)
        plan = self._plan(name)
        values = {p.key: p.default() if p.fresh else p.default for p in plan}
        if fields:
            matched = 0
            for p in plan:
                if p.key in fields:
                    try:
                        values[p.key] = _convert_array(p.desc, fields[p.key])
                    except (TypeError, ValueError) as exc:
                        raise FieldError(p.key, name, str(exc)) from exc
                    matched += 1
            if matched != len(fields) or hashing.EMPTY_MEMBER[0] in fields:
                known = {p.key for p in plan} - {hashing.EMPTY_MEMBER[0]}
                wrong = next(k for k in fields if k not in known)
                valid = ", ".join(p.key for p in plan if p.key in known) or "none"
                raise FieldError(wrong, name, f"no such field; valid fields: {valid}")
        return self._rb.types[name](**values)

    # -- CDR --------------------------------------------------------------------------------

    def encoder(self, name: str) -> Callable[[Any], bytes]:
        """Return a serializer of `name` for one publisher: `serialize`'s bytes, faster.

        Faster while the messages keep their shape: names and lengths (see `cdr_template`).
        """
        from ar4sim.msgs.cdr_template import ShapeEncoder

        self._message_name(name)
        return ShapeEncoder(self, name)

    def field_definitions(self) -> dict[str, Any]:
        """Return rosbags' field definitions of every message type, by name."""
        return self._rb.fielddefs

    def serialize(self, msg: Any, name: str) -> bytes:
        """Return ``msg`` as CDR little endian with its 4-byte header, the bytes rmw sends."""
        try:
            return bytes(self._rb.serialize_cdr(msg, name, little_endian=True))
        except Exception as exc:  # noqa: BLE001 - any failure becomes one clear error below
            failure = exc
        if name not in self._kinds:
            raise self._unknown(name)
        self._message_name(name)
        declared = getattr(msg, "__msgtype__", None)
        if declared != name:
            raise SerializationError(
                f"cannot serialise a {declared or type(msg).__name__} as {name}; "
                f"build it with store.new({name!r})"
            )
        # Lists where numpy arrays belong are the usual cause; repair a copy and retry.
        repaired = self._repaired(msg, name, "")
        try:
            return bytes(self._rb.serialize_cdr(repaired, name, little_endian=True))
        except Exception as exc:  # noqa: BLE001
            problem = self._first_bad_value(repaired, name, "")
            detail = str(problem) if problem is not None else f"{name}: {exc}"
            raise SerializationError(f"cannot serialise {detail}") from failure

    def _first_bad_value(self, msg: Any, name: str, path: str) -> FieldError | None:
        """Return the error of the first field whose value does not fit its type, if any."""
        for fname, desc in self._raw_fields(name):
            where = f"{path}.{fname}" if path else fname
            value = getattr(msg, normalize_fieldname(fname))
            node = desc[0]
            try:
                if node == Nodetype.BASE:
                    base_value(value, desc[1][0], desc[1][1], where, name, lenient=False)
                    continue
                if node == Nodetype.NAME:
                    problem = self._first_bad_value(value, desc[1], where)
                    if problem is not None:
                        return problem
                    continue
                (inner_node, inner), _ = desc[1]
                for i, item in enumerate(value):
                    if inner_node == Nodetype.NAME:
                        problem = self._first_bad_value(item, inner, f"{where}[{i}]")
                        if problem is not None:
                            return problem
                    else:
                        base_value(item, inner[0], inner[1], f"{where}[{i}]", name, lenient=False)
            except FieldError as exc:
                return exc
            except (AttributeError, TypeError) as exc:
                return FieldError(where, name, f"cannot be read: {exc}")
        return None

    def _repaired(self, msg: Any, name: str, path: str) -> Any:
        """Return a copy of ``msg`` with list values of numeric arrays turned into numpy."""
        values = {}
        for fname, desc in self._raw_fields(name):
            key = normalize_fieldname(fname)
            where = f"{path}.{fname}" if path else fname
            if not hasattr(msg, key):
                raise SerializationError(f"field {where!r} of {name} is missing")
            value = getattr(msg, key)
            node = desc[0]
            if node == Nodetype.NAME:
                value = self._repaired(value, desc[1], where)
            elif node in (Nodetype.ARRAY, Nodetype.SEQUENCE):
                (inner_node, inner), _ = desc[1]
                if inner_node == Nodetype.NAME:
                    value = [self._repaired(v, inner, f"{where}[{i}]") for i, v in enumerate(value)]
                else:
                    try:
                        value = _convert_array(desc, value)
                    except (TypeError, ValueError) as exc:
                        raise SerializationError(f"field {where!r} of {name}: {exc}") from exc
            values[key] = value
        return self._rb.types[name](**values)

    def deserialize(self, data: bytes | bytearray | memoryview, name: str) -> Any:
        """Return the message a CDR payload (with its 4-byte header) holds.

        Raises DeserializationError for a payload that is truncated, too long, not CDR, or
        holding more than a bounded string or sequence of the type allows (whatever the bytes,
        nothing else: a length prefix larger than the payload is refused before it is used);
        UnknownTypeError for a `name` that is no message type of the store.
        """
        try:
            msgdef = self._rb.get_msgdef(name)
        except KeyError:
            self._message_name(name)
            raise self._unknown(name) from None
        view = memoryview(data)
        header = bytes(view[:2])
        if len(view) < 4 or header not in (_HEADER_LE, _HEADER_BE):
            raise DeserializationError(
                f"{name}: payload of {len(view)} bytes does not start with a CDR header "
                f"(00 01 00 00 little endian or 00 00 00 00 big endian)"
            )
        read = msgdef.deserialize_cdr_le if header == _HEADER_LE else msgdef.deserialize_cdr_be
        # Numeric arrays come back as views of the buffer; a private copy makes them writable
        # (as rclpy's are) without tying them to the caller's bytes.
        body = memoryview(bytearray(view[4:]))
        try:
            message, end = read(body, 0, msgdef.cls, self._rb)
        except Exception as exc:  # noqa: BLE001 - garbage can fail in many ways; report one
            raise DeserializationError(
                f"{name}: cannot read {len(view)}-byte payload: {exc}"
            ) from exc
        if end > len(body):
            raise DeserializationError(
                f"{name}: payload is truncated: {len(view)} bytes, needs {end + 4}"
            )
        if len(body) - end > _MAX_TRAILING_PADDING:
            raise DeserializationError(
                f"{name}: {len(body) - end} bytes left over after the message "
                f"({len(view)}-byte payload); is it another type?"
            )
        check = self._nested_bound_check(name)
        if check is not None:
            problem = check(message, "")
            if problem is not None:
                raise DeserializationError(f"{name}: {problem}")
        return message

    def _compile_bound_check(self, name: str) -> _BoundCheck | None:
        """Return a check of the bounded strings and sequences in `name`, or None if none.

        rosbags reads `string<=N` and `T[<=N]` as unbounded; a C or C++ node's bounded
        container cannot hold more, so rmw refuses such a payload, and so does the store.
        """
        checks = []
        for fname, desc in self._raw_fields(name):
            check = self._value_bound_check(desc)
            if check is not None:
                checks.append((normalize_fieldname(fname), fname, check))
        if not checks:
            return None

        def check_message(msg: Any, path: str) -> str | None:
            for key, fname, check in checks:
                problem = check(getattr(msg, key), f"{path}{fname}")
                if problem is not None:
                    return problem
            return None

        return check_message

    def _value_bound_check(self, desc: Any) -> _BoundCheck | None:
        """Return the bound check of one field's value (described by `desc`), or None."""
        node = desc[0]
        if node == Nodetype.BASE:
            base, bound = desc[1]
            if not bound or base not in ("string", "wstring"):
                return None

            def check_string(value: Any, where: str) -> str | None:
                # A C bounded string holds `bound` bytes; characters never outnumber them.
                if len(value) > bound or len(value.encode()) > bound:
                    return f"field {where!r} holds {len(value.encode())} bytes, at most {bound}"
                return None

            return check_string
        if node == Nodetype.NAME:
            nested = self._nested_bound_check(desc[1])
            if nested is None:
                return None
            return lambda value, where: nested(value, f"{where}.")
        inner, size = desc[1]
        limit = size if node == Nodetype.SEQUENCE else 0
        item_check = self._value_bound_check(inner)
        if not limit and item_check is None:
            return None

        def check_items(values: Any, where: str) -> str | None:
            if limit and len(values) > limit:
                return f"field {where!r} holds {len(values)} items, at most {limit}"
            if item_check is not None:
                for i, value in enumerate(values):
                    problem = item_check(value, f"{where}[{i}]")
                    if problem is not None:
                        return problem
            return None

        return check_items

    def _nested_bound_check(self, name: str) -> _BoundCheck | None:
        """Return the (cached) bound check of a message type, or None if it has no bounds."""
        check = self._bound_checks.get(name, _UNCHECKED)
        if check is _UNCHECKED:
            check = self._bound_checks[name] = self._compile_bound_check(name)
        return check


# A bound check takes a value and where it is ("goal.trajectory.joint_names"); it returns what
# is wrong with it, or None.
_BoundCheck = Callable[[Any, str], "str | None"]
_UNCHECKED: Any = object()


def _convert_array(desc: Any, value: Any) -> Any:
    """Return ``value`` as a numpy array when ``desc`` is a numeric array or sequence."""
    if desc[0] not in (Nodetype.ARRAY, Nodetype.SEQUENCE):
        return value
    (inner_node, inner), size = desc[1]
    if inner_node != Nodetype.BASE or inner[0] not in NUMPY_DTYPES:
        return value
    dtype = NUMPY_DTYPES[inner[0]]
    if isinstance(value, np.ndarray) and value.dtype == dtype:
        array = value
    elif isinstance(value, bytes | bytearray | memoryview) and dtype is np.uint8:
        array = np.frombuffer(value, dtype=np.uint8).copy()
    else:
        array = np.asarray(value, dtype=dtype)
    if array.ndim != 1:
        raise ValueError(f"expected a flat sequence of {inner[0]}, got shape {array.shape}")
    if desc[0] == Nodetype.ARRAY and len(array) != size:
        raise ValueError(f"expected exactly {size} values, got {len(array)}")
    if desc[0] == Nodetype.SEQUENCE and size and len(array) > size:
        raise ValueError(f"expected at most {size} values, got {len(array)}")
    return array


_BYTE = (Nodetype.BASE, ("byte", 0))
_UINT8 = (Nodetype.BASE, ("uint8", 0))


def _is_byte(desc: Any) -> bool:
    """Tell whether a field is a byte or an array or sequence of bytes."""
    if desc[0] in (Nodetype.ARRAY, Nodetype.SEQUENCE):
        return bool(desc[1][0] == _BYTE)
    return bool(desc == _BYTE)


def _unsigned(desc: Any) -> Any:
    """Return a byte field descriptor with uint8 in place of byte."""
    if desc[0] in (Nodetype.ARRAY, Nodetype.SEQUENCE):
        return (desc[0], (_UINT8, desc[1][1]))
    return _UINT8


def _written_default(desc: Any, value: Any) -> Any:
    """Return a default as written in a definition, in the field's Python type."""
    if desc[0] == Nodetype.BASE and desc[1][0].startswith("float"):
        return float(value)
    if desc[0] == Nodetype.BASE or desc[0] == Nodetype.NAME:
        return value
    return _convert_array(desc, list(value))


def _literal(value: Any) -> str:
    """Return a constant or default value spelt as in a .msg file."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list | tuple | np.ndarray):
        return "[" + ", ".join(_literal(v) for v in value) + "]"
    return str(value)


def _type_spelling(desc: Any, package: str) -> str:
    """Return a field type spelt as in a .msg file of ``package``."""
    node = desc[0]
    suffix = ""
    inner = desc
    if node in (Nodetype.ARRAY, Nodetype.SEQUENCE):
        inner, size = desc[1]
        if node == Nodetype.ARRAY:
            suffix = f"[{size}]"
        else:
            suffix = f"[<={size}]" if size else "[]"
    if inner[0] == Nodetype.NAME:
        pkg, kind, base = split_name(inner[1])
        # .msg files name msg types without their folder; derived types keep it.
        if kind != "msg":
            spelt = inner[1]
        else:
            spelt = base if pkg == package else f"{pkg}/{base}"
    else:
        base, bound = inner[1]
        spelt = f"{base}<={bound}" if bound else base
    return spelt + suffix


def user_interface_packages(
    known: set[str], environ: Mapping[str, str] | None = None
) -> list[Path]:
    """Return the package folders with interfaces under the prefixes of ``AMENT_PREFIX_PATH``.

    ``<prefix>/share/<pkg>`` counts where it holds a ``msg``, ``srv`` or ``action`` folder and
    ``pkg`` is not in ``known`` (the store's own packages: a ROS 2 install on the path brings
    its own copy of those, which must neither clash with the store's nor slow it). The first
    prefix holding a package wins, as ROS 2 overlays do.
    """
    env = os.environ if environ is None else environ
    found: dict[str, Path] = {}
    for prefix in env.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if not prefix:
            continue
        try:
            with os.scandir(os.path.join(prefix, "share")) as entries:
                candidates = [e for e in entries if e.name not in known and e.name not in found]
        except OSError:  # no share folder: nothing of this prefix to add
            continue
        for entry in candidates:
            if _has_interface_folder(entry.path):
                found[entry.name] = Path(entry.path)
    return [found[name] for name in sorted(found)]


def _has_interface_folder(package: str) -> bool:
    """Tell whether a package folder holds a ``msg``, ``srv`` or ``action`` folder."""
    try:
        with os.scandir(package) as entries:
            return any(e.name in KINDS and e.is_dir() for e in entries)
    except OSError:  # not a folder, or unreadable
        return False


def _package_names(store: TypeStore) -> set[str]:
    """Return the packages of which ``store`` holds types."""
    return {split_name(name).package for name in store.names()}


@functools.lru_cache(maxsize=1)
def _bundled_store() -> TypeStore:
    """Build the default store (once; the result is cached).

    The bundled interfaces, and those of users' packages on ``AMENT_PREFIX_PATH``. Definitions
    there that do not build (a bad file, a type nobody defines) are left out with a warning on
    stderr: a user's broken package must not stop every command.
    """
    bundled = TypeStore()
    users = user_interface_packages(_package_names(bundled))
    if not users:
        return bundled
    try:
        return TypeStore(packages=users)
    except DefinitionError as exc:
        where = ", ".join(str(folder) for folder in users)
        print(
            f"ar4sim: the interfaces of the packages {where} (on AMENT_PREFIX_PATH) are left "
            f"out of the message store: {exc}",
            file=sys.stderr,
        )
        return bundled


# Two threads asking at start-up must get one store, or their message classes would differ.
_BUILD_LOCK = threading.Lock()


def default_store() -> TypeStore:
    """Return the process-wide store (bundled and users' interfaces), built on first use."""
    with _BUILD_LOCK:
        return _bundled_store()
