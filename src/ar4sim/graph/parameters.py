"""Node parameters: typed values, descriptors, overrides and the set callbacks, as rclpy has them.

A ``ParameterStore`` holds one node's parameters. Declaring takes the override (from
`--ros-args`, parameter files or launch) in place of the default and checks its type; setting runs
the descriptor checks, then the on-set callbacks, and reports every accepted change to the
listeners (the node publishes them on `/parameter_events`).
"""

from __future__ import annotations

import array
import builtins
import enum
import math
import threading
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

from ar4sim.graph.errors import GraphError

#: Separator of nested parameter names (`constraints.joint_1.goal`).
PARAMETER_SEPARATOR = "."
#: ListParameters depth meaning "all levels".
DEPTH_RECURSIVE = 0
#: Relative tolerance of floating point range edges and steps (rclpy's PARAM_REL_TOL).
PARAM_REL_TOL = 1e-6


class ParameterError(GraphError):
    """A parameter operation was refused: undeclared, re-declared, wrong type, bad value."""


class ParameterNotDeclaredError(ParameterError):
    """A parameter was read or set without being declared, and the node does not allow that."""

    def __init__(self, names: str | Sequence[str], where: str = "") -> None:
        self.names = [names] if isinstance(names, str) else list(names)
        place = f" on {where}" if where else ""
        super().__init__(
            f"parameter(s) {', '.join(repr(n) for n in self.names)} not declared{place}; "
            "declare them first or create the node with allow_undeclared_parameters=True"
        )


class ParameterAlreadyDeclaredError(ParameterError):
    """A parameter was declared twice."""

    def __init__(self, name: str, where: str = "") -> None:
        self.name = name
        place = f" on {where}" if where else ""
        super().__init__(f"parameter '{name}' is already declared{place}")


class InvalidParameterTypeError(ParameterError):
    """A parameter's value (an override, or a set) does not have the declared type."""

    def __init__(self, name: str, expected: ParameterType, given: ParameterType, origin: str):
        self.name = name
        self.expected = expected
        self.given = given
        super().__init__(
            f"parameter '{name}' is declared {expected.name} but {origin} gives {given.name}; "
            "give a value of the declared type or declare it with dynamic_typing=True"
        )


class InvalidParameterValueError(ParameterError):
    """A parameter's value was refused by a descriptor check or an on-set callback."""

    def __init__(self, name: str, value: Any, reason: str) -> None:
        self.name = name
        self.value = value
        self.reason = reason
        super().__init__(f"parameter '{name}' = {value!r} refused: {reason}")


class ParameterImmutableError(ParameterError):
    """A read-only parameter was undeclared."""

    def __init__(self, name: str) -> None:
        self.name = name
        super().__init__(f"parameter '{name}' is read-only and cannot be undeclared")


class ParameterUninitializedError(ParameterError):
    """A statically typed parameter without a value was read."""

    def __init__(self, name: str) -> None:
        self.name = name
        super().__init__(
            f"parameter '{name}' is declared with a type but has no value; pass it with "
            f"-p {name}:=VALUE or in a parameter file"
        )


class ParameterType(enum.IntEnum):
    """The type of a parameter value, numbered as rcl_interfaces/msg/ParameterType."""

    NOT_SET = 0
    BOOL = 1
    INTEGER = 2
    DOUBLE = 3
    STRING = 4
    BYTE_ARRAY = 5
    BOOL_ARRAY = 6
    INTEGER_ARRAY = 7
    DOUBLE_ARRAY = 8
    STRING_ARRAY = 9

    @classmethod
    def from_value(cls, value: Any) -> ParameterType:
        """Return the type of a Python value as rclpy infers it; raise ParameterError if none.

        An empty list is a BYTE_ARRAY, as in rclpy.
        """
        if value is None:
            return cls.NOT_SET
        if isinstance(value, bool):
            return cls.BOOL
        if isinstance(value, int):
            return cls.INTEGER
        if isinstance(value, float):
            return cls.DOUBLE
        if isinstance(value, str):
            return cls.STRING
        if isinstance(value, (list, tuple, array.array)):
            for kind, element in (
                (cls.BYTE_ARRAY, bytes),
                (cls.BOOL_ARRAY, bool),
                (cls.INTEGER_ARRAY, int),
                (cls.DOUBLE_ARRAY, float),
                (cls.STRING_ARRAY, str),
            ):
                if all(isinstance(v, element) for v in value):
                    return kind
            raise ParameterError(
                f"the list {value!r} mixes element types; a parameter list holds only bools, "
                "only integers, only doubles, only strings or only single bytes"
            )
        raise ParameterError(
            f"{value!r} ({type(value).__name__}) is not a parameter value; valid: None, bool, "
            "int, float, str, or a list of one of bytes, bool, int, float, str"
        )

    def check(self, value: Any) -> bool:
        """Return whether ``value`` is a value of this type."""
        if self is ParameterType.NOT_SET:
            return value is None
        scalar = _SCALAR_CLASS.get(self)
        if scalar is not None:
            if scalar is int:
                return isinstance(value, int) and not isinstance(value, bool)
            return isinstance(value, scalar)
        element = _ELEMENT_CLASS[self]
        if not isinstance(value, (list, tuple, array.array)):
            return False
        if self is ParameterType.BYTE_ARRAY:
            return all(isinstance(v, bytes) and len(v) == 1 for v in value)
        if element is int:
            return all(isinstance(v, int) and not isinstance(v, bool) for v in value)
        return all(isinstance(v, element) for v in value)


_SCALAR_CLASS: dict[ParameterType, type] = {
    ParameterType.BOOL: bool,
    ParameterType.INTEGER: int,
    ParameterType.DOUBLE: float,
    ParameterType.STRING: str,
}
_ELEMENT_CLASS: dict[ParameterType, type] = {
    ParameterType.BYTE_ARRAY: bytes,
    ParameterType.BOOL_ARRAY: bool,
    ParameterType.INTEGER_ARRAY: int,
    ParameterType.DOUBLE_ARRAY: float,
    ParameterType.STRING_ARRAY: str,
}


@dataclass(frozen=True)
class Parameter:
    """A named parameter value; its type is inferred from the value unless given."""

    name: str
    value: Any = None
    type_: ParameterType | None = None

    def __post_init__(self) -> None:
        value = self.value
        if isinstance(value, (tuple, array.array)):
            value = list(value)
            object.__setattr__(self, "value", value)
        inferred = ParameterType.from_value(value) if self.type_ is None else self.type_
        if not isinstance(inferred, ParameterType):
            raise ParameterError(f"parameter '{self.name}': type must be a ParameterType")
        if not inferred.check(value):
            raise ParameterError(
                f"parameter '{self.name}': type {inferred.name} and value {value!r} do not agree"
            )
        object.__setattr__(self, "type_", inferred)

    @property
    def type(self) -> ParameterType:
        """Return the parameter's type."""
        assert self.type_ is not None
        return self.type_


@dataclass(frozen=True)
class IntegerRange:
    """Allowed integers: ``from_value`` to ``to_value`` inclusive, every ``step`` (0: any)."""

    from_value: int
    to_value: int
    step: int = 0


@dataclass(frozen=True)
class FloatingPointRange:
    """Allowed doubles: ``from_value`` to ``to_value`` inclusive, every ``step`` (0: any)."""

    from_value: float
    to_value: float
    step: float = 0.0


@dataclass(frozen=True)
class ParameterDescriptor:
    """What a parameter is: type, description, constraints, read-only, dynamic typing, range."""

    name: str = ""
    type: int = ParameterType.NOT_SET
    description: str = ""
    additional_constraints: str = ""
    read_only: bool = False
    dynamic_typing: bool = False
    floating_point_range: FloatingPointRange | None = None
    integer_range: IntegerRange | None = None


@dataclass(frozen=True)
class SetResult:
    """The outcome of setting parameters: successful, or the reason why not."""

    successful: bool
    reason: str = ""


@dataclass(frozen=True)
class ListResult:
    """Parameter names and their prefixes, as rcl_interfaces/msg/ListParametersResult."""

    names: list[str] = field(default_factory=list)
    prefixes: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class ParameterChange:
    """The parameters one accepted operation added, changed and deleted."""

    new: list[Parameter] = field(default_factory=list)
    changed: list[Parameter] = field(default_factory=list)
    deleted: list[Parameter] = field(default_factory=list)


PreSetCallback = Callable[[list[Parameter]], list[Parameter]]
OnSetCallback = Callable[[list[Parameter]], SetResult]
PostSetCallback = Callable[[list[Parameter]], None]
ChangeListener = Callable[[ParameterChange], None]


def _integer_range_result(name: str, value: int, bounds: IntegerRange) -> SetResult:
    low, high = sorted((bounds.from_value, bounds.to_value))
    if value in (low, high):
        return SetResult(True)
    if not low < value < high:
        return SetResult(
            False, f"Parameter {name} out of range. Min: {low}, Max: {high}, value: {value}"
        )
    if bounds.step != 0 and (value - low) % bounds.step != 0:
        return SetResult(
            False,
            f"The parameter value for {name} is not a valid step. Min: {low}, max: {high}, "
            f"value: {value}, step: {bounds.step}",
        )
    return SetResult(True)


def _floating_range_result(name: str, value: float, bounds: FloatingPointRange) -> SetResult:
    low, high = sorted((bounds.from_value, bounds.to_value))
    if math.isclose(value, low, rel_tol=PARAM_REL_TOL) or math.isclose(
        value, high, rel_tol=PARAM_REL_TOL
    ):
        return SetResult(True)
    if not low < value < high:
        return SetResult(
            False, f"Parameter {name} out of range. Min: {low}, Max: {high}, value: {value}"
        )
    if bounds.step != 0.0:
        steps = round((value - low) / bounds.step)
        if not math.isclose(low + steps * bounds.step, value, rel_tol=PARAM_REL_TOL):
            return SetResult(
                False,
                f"The parameter value for {name} is not close enough to a valid step. "
                f"Min: {low}, max: {high}, value: {value}, step: {bounds.step}",
            )
    return SetResult(True)


def validate_parameter_name(name: str, where: str = "") -> str:
    """Return ``name`` when it can name a parameter (any non-empty string); raise otherwise."""
    if not isinstance(name, str) or not name:
        place = f" on {where}" if where else ""
        raise ParameterError(f"invalid parameter name {name!r}{place}: it must not be empty")
    return name


class ParameterStore:
    """The parameters of one node: declared values, their descriptors and the set callbacks."""

    def __init__(
        self,
        overrides: Mapping[str, Any] | None = None,
        *,
        allow_undeclared_parameters: bool = False,
        automatically_declare_parameters_from_overrides: bool = False,
        where: str = "",
    ) -> None:
        self._overrides: dict[str, Parameter] = {
            name: value if isinstance(value, Parameter) else Parameter(name, value)
            for name, value in (overrides or {}).items()
        }
        self._values: dict[str, Parameter] = {}
        self._descriptors: dict[str, ParameterDescriptor] = {}
        self._pre_set: list[PreSetCallback] = []
        self._on_set: list[OnSetCallback] = []
        self._post_set: list[PostSetCallback] = []
        self._listeners: list[ChangeListener] = []
        self.allow_undeclared_parameters = allow_undeclared_parameters
        self.where = where
        # Service callbacks may set parameters from executor threads while the node declares;
        # re-entrant so a callback may read the store.
        self._lock = threading.RLock()
        if automatically_declare_parameters_from_overrides:
            for name, parameter in self._overrides.items():
                self.declare(
                    name, parameter.value, ParameterDescriptor(), ignore_override=True
                )

    # -- callbacks and listeners -------------------------------------------------------------

    def add_pre_set_callback(self, callback: PreSetCallback) -> None:
        """Add a callback that may rewrite the list of parameters before it is checked."""
        self._pre_set.insert(0, callback)

    def add_on_set_callback(self, callback: OnSetCallback) -> None:
        """Add a callback that accepts or refuses parameters before they are set (runs first)."""
        self._on_set.insert(0, callback)

    def add_post_set_callback(self, callback: PostSetCallback) -> None:
        """Add a callback told of parameters once they are set."""
        self._post_set.insert(0, callback)

    def remove_pre_set_callback(self, callback: PreSetCallback) -> None:
        """Remove a pre-set callback; raise ValueError when it was not added."""
        self._pre_set.remove(callback)

    def remove_on_set_callback(self, callback: OnSetCallback) -> None:
        """Remove an on-set callback; raise ValueError when it was not added."""
        self._on_set.remove(callback)

    def remove_post_set_callback(self, callback: PostSetCallback) -> None:
        """Remove a post-set callback; raise ValueError when it was not added."""
        self._post_set.remove(callback)

    def add_change_listener(self, listener: ChangeListener) -> None:
        """Add a listener told of each accepted change (the source of parameter events)."""
        self._listeners.append(listener)

    # -- reading ------------------------------------------------------------------------------

    @property
    def overrides(self) -> dict[str, Parameter]:
        """Return the overrides this store was given, by name."""
        return dict(self._overrides)

    def names(self) -> list[str]:
        """Return the names of the declared parameters, in declaration order."""
        return list(self._values)

    def has(self, name: str) -> bool:
        """Return whether parameter ``name`` is declared."""
        return name in self._values

    def get(self, name: str) -> Parameter:
        """Return parameter ``name``; raise when undeclared (unless allowed) or uninitialized."""
        parameter = self._values.get(name)
        if parameter is not None:
            dynamic = self._descriptors[name].dynamic_typing
            if parameter.type is not ParameterType.NOT_SET or dynamic:
                return parameter
            raise ParameterUninitializedError(name)
        if self.allow_undeclared_parameters:
            return Parameter(name)
        raise ParameterNotDeclaredError(name, self.where)

    def get_many(self, names: Iterable[str]) -> list[Parameter]:
        """Return the parameters ``names``, with the rules of ``get``."""
        return [self.get(name) for name in names]

    def get_or(self, name: str, alternative: Parameter | None = None) -> Parameter:
        """Return parameter ``name``, or ``alternative`` when it is undeclared or has no value."""
        parameter = self._values.get(name)
        if parameter is None or parameter.type is ParameterType.NOT_SET:
            return alternative if alternative is not None else Parameter(name)
        return parameter

    def get_by_prefix(self, prefix: str) -> dict[str, Parameter]:
        """Return the parameters under ``prefix`` keyed by the rest of their names."""
        start = prefix + PARAMETER_SEPARATOR if prefix else ""
        return {
            name[len(start) :]: parameter
            for name, parameter in self._values.items()
            if name.startswith(start)
        }

    def describe(self, name: str) -> ParameterDescriptor:
        """Return the descriptor of ``name``; a default one for undeclared ones when allowed."""
        if name in self._descriptors:
            return self._descriptors[name]
        if self.allow_undeclared_parameters:
            return ParameterDescriptor(name=name, dynamic_typing=True)
        raise ParameterNotDeclaredError(name, self.where)

    def describe_many(self, names: Iterable[str]) -> list[ParameterDescriptor]:
        """Return the descriptors of ``names``, with the rules of ``describe``."""
        return [self.describe(name) for name in names]

    def type_of(self, name: str) -> ParameterType:
        """Return the type of parameter ``name`` (NOT_SET for undeclared ones when allowed)."""
        if name in self._values:
            return self._values[name].type
        if self.allow_undeclared_parameters:
            return ParameterType.NOT_SET
        raise ParameterNotDeclaredError(name, self.where)

    def types(self, names: Iterable[str]) -> list[ParameterType]:
        """Return the types of ``names``, with the rules of ``type_of``."""
        return [self.type_of(name) for name in names]

    def list(self, prefixes: Sequence[str] = (), depth: int = DEPTH_RECURSIVE) -> ListResult:
        """Return names and prefixes as ListParameters does: ``depth`` 0 means every level."""
        if depth < 0:
            raise ParameterError(f"list depth must be 0 (recursive) or more, got {depth}")

        def shallow(text: str) -> bool:
            return text.count(PARAMETER_SEPARATOR) < depth

        recursive = not prefixes and depth == DEPTH_RECURSIVE
        result = ListResult()
        for name in self._values:
            if not recursive and not (not prefixes and shallow(name)):
                matches = any(
                    name == prefix
                    or (
                        name.startswith(prefix + PARAMETER_SEPARATOR)
                        and (depth == DEPTH_RECURSIVE or shallow(name[len(prefix) + 1 :]))
                    )
                    for prefix in prefixes
                )
                if not matches:
                    continue
            result.names.append(name)
            separator = name.rfind(PARAMETER_SEPARATOR)
            if separator != -1 and name[:separator] not in result.prefixes:
                result.prefixes.append(name[:separator])
        return result

    # -- declaring ----------------------------------------------------------------------------

    def declare(
        self,
        name: str,
        default: Any = None,
        descriptor: ParameterDescriptor | None = None,
        *,
        ignore_override: bool = False,
    ) -> Parameter:
        """Declare ``name`` and return it with its value: the override if any, else ``default``.

        The type comes from ``default`` (or ``default`` may be a ParameterType, for a typed
        parameter without a value), unless ``descriptor.dynamic_typing``. A declared name, a
        wrong override type or a refusing on-set callback raise ParameterError.
        """
        with self._lock:
            return self._declare(name, default, descriptor, ignore_override)

    def _declare(
        self,
        name: str,
        default: Any,
        descriptor: ParameterDescriptor | None,
        ignore_override: bool,
    ) -> Parameter:
        validate_parameter_name(name, self.where)
        if name in self._values:
            raise ParameterAlreadyDeclaredError(name, self.where)
        descriptor = descriptor or ParameterDescriptor(dynamic_typing=default is None)
        value: Any = default
        if isinstance(default, ParameterType):
            if default is ParameterType.NOT_SET:
                raise ParameterError(
                    f"parameter '{name}': cannot declare a parameter statically typed NOT_SET"
                )
            if descriptor.dynamic_typing:
                raise ParameterError(
                    f"parameter '{name}': a type and dynamic_typing=True exclude each other"
                )
            descriptor = replace(descriptor, type=int(default))
            value = None
        elif not descriptor.dynamic_typing:
            declared = ParameterType.from_value(default)
            if declared is ParameterType.NOT_SET:
                raise ParameterError(
                    f"parameter '{name}': a statically typed parameter needs a default value "
                    "or a ParameterType; pass one, or a descriptor with dynamic_typing=True"
                )
            descriptor = replace(descriptor, type=int(declared))
        origin = "the default"
        if not ignore_override and name in self._overrides:
            value = self._overrides[name].value
            origin = "the override (from --ros-args, a parameter file or launch)"
        parameter = Parameter(name, value)
        descriptor = replace(descriptor, name=name)
        if not descriptor.dynamic_typing and parameter.type not in (
            ParameterType.NOT_SET,
            ParameterType(descriptor.type),
        ):
            raise InvalidParameterTypeError(
                name, ParameterType(descriptor.type), parameter.type, origin
            )
        result = self._commit([parameter], {name: descriptor}, declaring=True)
        if not result.successful:
            raise InvalidParameterValueError(name, parameter.value, result.reason)
        return self._values[name]

    def undeclare(self, name: str) -> None:
        """Remove parameter ``name``; raise when it is undeclared or read-only."""
        with self._lock:
            if name not in self._values:
                raise ParameterNotDeclaredError(name, self.where)
            if self._descriptors[name].read_only:
                raise ParameterImmutableError(name)
            del self._values[name]
            del self._descriptors[name]

    # -- setting ------------------------------------------------------------------------------

    def set(self, parameters: Iterable[Parameter]) -> builtins.list[SetResult]:
        """Set each parameter on its own and return one result per parameter."""
        return [self.set_atomically([parameter]) for parameter in parameters]

    def set_atomically(self, parameters: Iterable[Parameter]) -> SetResult:
        """Set all the parameters or none; undeclared ones raise unless the store allows them.

        A parameter set to NOT_SET (value None) is undeclared.
        """
        with self._lock:
            return self._set_atomically(list(parameters))

    def _set_atomically(self, batch: builtins.list[Parameter]) -> SetResult:
        if self._pre_set:
            rewritten: builtins.list[Parameter] = []
            for callback in self._pre_set:
                rewritten.extend(callback(batch))
            batch = rewritten
            if not batch:
                return SetResult(
                    False,
                    "parameter list cannot be empty, this might be due to "
                    "pre_set_parameters_callback modifying the original parameters list.",
                )
        undeclared = [p.name for p in batch if p.name not in self._values]
        if undeclared and not self.allow_undeclared_parameters:
            raise ParameterNotDeclaredError(undeclared, self.where)
        return self._commit(batch, None, declaring=False)

    def _check(
        self, parameter: Parameter, descriptor: ParameterDescriptor, check_read_only: bool
    ) -> SetResult:
        """Return whether ``parameter`` passes its descriptor (read-only, type, range)."""
        if check_read_only and descriptor.read_only:
            return SetResult(False, f"Trying to set a read-only parameter: {parameter.name}.")
        if not descriptor.dynamic_typing:
            if parameter.name in self._values and parameter.type is ParameterType.NOT_SET:
                return SetResult(False, "Static parameter cannot be undeclared")
            if parameter.type not in (ParameterType.NOT_SET, ParameterType(descriptor.type)):
                return SetResult(
                    False,
                    f"Wrong parameter type, expected '{ParameterType(descriptor.type).name}' "
                    f"got '{parameter.type.name}'",
                )
        if parameter.type is ParameterType.INTEGER and descriptor.integer_range is not None:
            return _integer_range_result(parameter.name, parameter.value, descriptor.integer_range)
        if (
            parameter.type is ParameterType.DOUBLE
            and descriptor.floating_point_range is not None
        ):
            return _floating_range_result(
                parameter.name, parameter.value, descriptor.floating_point_range
            )
        return SetResult(True)

    def _commit(
        self,
        batch: builtins.list[Parameter],
        descriptors: Mapping[str, ParameterDescriptor] | None,
        declaring: bool,
    ) -> SetResult:
        """Check, ask the on-set callbacks, store, and tell listeners and post-set callbacks."""
        for parameter in batch:
            descriptor = (
                descriptors[parameter.name]
                if descriptors is not None
                else self._descriptors.get(parameter.name)
            )
            if descriptor is None:
                continue
            result = self._check(parameter, descriptor, check_read_only=not declaring)
            if not result.successful:
                return result
        for callback in self._on_set:
            answer = callback(batch)
            # A callback may answer with an rcl_interfaces SetParametersResult message.
            result = SetResult(bool(answer.successful), str(getattr(answer, "reason", "")))
            if not result.successful:
                return result
        change = ParameterChange()
        for parameter in batch:
            if not declaring and parameter.type is ParameterType.NOT_SET:
                change.deleted.append(parameter)
                self._values.pop(parameter.name, None)
                self._descriptors.pop(parameter.name, None)
                continue
            if descriptors is not None:
                self._descriptors[parameter.name] = descriptors[parameter.name]
            elif parameter.name not in self._descriptors:
                self._descriptors[parameter.name] = ParameterDescriptor(
                    name=parameter.name, dynamic_typing=True
                )
            previous = self._values.get(parameter.name)
            if previous is None or previous.type is ParameterType.NOT_SET:
                change.new.append(parameter)
            else:
                change.changed.append(parameter)
            self._values[parameter.name] = parameter
        for listener in self._listeners:
            listener(change)
        for post in self._post_set:
            post(batch)
        return SetResult(True)


# -- rcl_interfaces messages ---------------------------------------------------------------------


class MessageFactory(Protocol):
    """What the conversions need of a type store: ``new(type_name, **fields)``."""

    def new(self, name: str, /, **fields: Any) -> Any:  # noqa: D102
        ...


def _new(store: MessageFactory, type_name: str, **fields: Any) -> Any:
    # A message field called `name` would collide with the store's own `name` argument.
    name = fields.pop("name", None)
    msg = store.new(type_name, **fields)
    if name is not None:
        msg.name = name
    return msg


_VALUE_FIELD: dict[ParameterType, str] = {
    ParameterType.BOOL: "bool_value",
    ParameterType.INTEGER: "integer_value",
    ParameterType.DOUBLE: "double_value",
    ParameterType.STRING: "string_value",
    ParameterType.BYTE_ARRAY: "byte_array_value",
    ParameterType.BOOL_ARRAY: "bool_array_value",
    ParameterType.INTEGER_ARRAY: "integer_array_value",
    ParameterType.DOUBLE_ARRAY: "double_array_value",
    ParameterType.STRING_ARRAY: "string_array_value",
}


def parameter_value_to_dict(parameter: Parameter) -> dict[str, Any]:
    """Return the fields of the rcl_interfaces/msg/ParameterValue that holds ``parameter``."""
    fields: dict[str, Any] = {"type": int(parameter.type)}
    if parameter.type is ParameterType.NOT_SET:
        return fields
    value = parameter.value
    if parameter.type is ParameterType.BYTE_ARRAY:
        value = [b[0] for b in value]
    fields[_VALUE_FIELD[parameter.type]] = list(value) if isinstance(value, list) else value
    return fields


def _python_value(kind: ParameterType, raw: Any) -> Any:
    if kind is ParameterType.NOT_SET:
        return None
    if kind is ParameterType.BOOL:
        return bool(raw)
    if kind is ParameterType.INTEGER:
        return int(raw)
    if kind is ParameterType.DOUBLE:
        return float(raw)
    if kind is ParameterType.STRING:
        return str(raw)
    if kind is ParameterType.BYTE_ARRAY:
        # byte[] may come back signed; a ROS byte is one octet whatever the sign.
        return [b if isinstance(b, bytes) else bytes([int(b) & 0xFF]) for b in raw]
    element = _ELEMENT_CLASS[kind]
    return [element(v) for v in raw]


def parameter_from_fields(name: str, value_fields: Any) -> Parameter:
    """Return the Parameter of ``name`` from a ParameterValue message or its dict of fields."""

    def read(key: str, default: Any = None) -> Any:
        if isinstance(value_fields, Mapping):
            return value_fields.get(key, default)
        return getattr(value_fields, key, default)

    try:
        kind = ParameterType(int(read("type", 0)))
    except ValueError as exc:
        raise ParameterError(
            f"parameter '{name}': type {read('type')!r} is not a ParameterType (0 to 9)"
        ) from exc
    if kind is ParameterType.NOT_SET:
        return Parameter(name)
    default: Any = [] if kind >= ParameterType.BYTE_ARRAY else _SCALAR_CLASS[kind]()
    return Parameter(name, _python_value(kind, read(_VALUE_FIELD[kind], default)), kind)


def parameter_value_to_msg(store: MessageFactory, parameter: Parameter) -> Any:
    """Return an rcl_interfaces/msg/ParameterValue holding ``parameter``'s value."""
    return store.new("rcl_interfaces/msg/ParameterValue", **parameter_value_to_dict(parameter))


def parameter_to_msg(store: MessageFactory, parameter: Parameter) -> Any:
    """Return ``parameter`` as an rcl_interfaces/msg/Parameter."""
    return _new(
        store,
        "rcl_interfaces/msg/Parameter",
        name=parameter.name,
        value=parameter_value_to_msg(store, parameter),
    )


def parameter_from_msg(msg: Any) -> Parameter:
    """Return the Parameter an rcl_interfaces/msg/Parameter (message or dict) holds."""
    if isinstance(msg, Mapping):
        return parameter_from_fields(str(msg.get("name", "")), msg.get("value", {}))
    return parameter_from_fields(str(msg.name), msg.value)


def _range_msgs(
    store: MessageFactory, msg_type: str, bounds: IntegerRange | FloatingPointRange | None
) -> list[Any]:
    """Return `bounds` as the zero- or one-element list a ParameterDescriptor holds."""
    if bounds is None:
        return []
    return [
        store.new(
            msg_type, from_value=bounds.from_value, to_value=bounds.to_value, step=bounds.step
        )
    ]


def descriptor_to_msg(store: MessageFactory, descriptor: ParameterDescriptor) -> Any:
    """Return ``descriptor`` as an rcl_interfaces/msg/ParameterDescriptor."""
    fp = descriptor.floating_point_range
    ir = descriptor.integer_range
    return _new(
        store,
        "rcl_interfaces/msg/ParameterDescriptor",
        name=descriptor.name,
        type=int(descriptor.type),
        description=descriptor.description,
        additional_constraints=descriptor.additional_constraints,
        read_only=descriptor.read_only,
        dynamic_typing=descriptor.dynamic_typing,
        floating_point_range=_range_msgs(store, "rcl_interfaces/msg/FloatingPointRange", fp),
        integer_range=_range_msgs(store, "rcl_interfaces/msg/IntegerRange", ir),
    )


def descriptor_from_msg(msg: Any) -> ParameterDescriptor:
    """Return the ParameterDescriptor an rcl_interfaces/msg/ParameterDescriptor holds."""
    fp = list(msg.floating_point_range)
    ir = list(msg.integer_range)
    return ParameterDescriptor(
        name=str(msg.name),
        type=int(msg.type),
        description=str(msg.description),
        additional_constraints=str(msg.additional_constraints),
        read_only=bool(msg.read_only),
        dynamic_typing=bool(msg.dynamic_typing),
        floating_point_range=FloatingPointRange(
            float(fp[0].from_value), float(fp[0].to_value), float(fp[0].step)
        )
        if fp
        else None,
        integer_range=IntegerRange(int(ir[0].from_value), int(ir[0].to_value), int(ir[0].step))
        if ir
        else None,
    )


def set_result_to_msg(store: MessageFactory, result: SetResult) -> Any:
    """Return ``result`` as an rcl_interfaces/msg/SetParametersResult."""
    return store.new(
        "rcl_interfaces/msg/SetParametersResult",
        successful=result.successful,
        reason=result.reason,
    )


def list_result_to_msg(store: MessageFactory, result: ListResult) -> Any:
    """Return ``result`` as an rcl_interfaces/msg/ListParametersResult."""
    return store.new(
        "rcl_interfaces/msg/ListParametersResult",
        names=list(result.names),
        prefixes=list(result.prefixes),
    )


def parameter_event_to_msg(
    store: MessageFactory, change: ParameterChange, node: str, stamp: Any
) -> Any:
    """Return ``change`` of node ``node`` (fully qualified) as an rcl_interfaces ParameterEvent."""
    return store.new(
        "rcl_interfaces/msg/ParameterEvent",
        stamp=stamp,
        node=node,
        new_parameters=[parameter_to_msg(store, p) for p in change.new],
        changed_parameters=[parameter_to_msg(store, p) for p in change.changed],
        deleted_parameters=[parameter_to_msg(store, p) for p in change.deleted],
    )
