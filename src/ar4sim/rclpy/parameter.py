"""Parameter (rclpy's): a name, a `Parameter.Type` and a value, convertible to and from messages.

`_to_graph`/`_from_graph` are the one mapping onto the graph's `ar4sim.graph.parameters`, whose
`ParameterStore` holds a node's parameters.
"""

from __future__ import annotations

import array
from enum import Enum
from typing import Any

import yaml

from ar4sim.graph.parameters import Parameter as GraphParameter
from ar4sim.graph.parameters import ParameterError
from ar4sim.graph.parameters import ParameterType as GraphParameterType

_VALUE_FIELDS = {
    1: "bool_value",
    2: "integer_value",
    3: "double_value",
    4: "string_value",
    5: "byte_array_value",
    6: "bool_array_value",
    7: "integer_array_value",
    8: "double_array_value",
    9: "string_array_value",
}


def _msg_class(name: str) -> Any:
    from ar4sim.rclpy.impl.convert import interface_class

    return interface_class(f"rcl_interfaces/msg/{name}")


class Parameter:
    """A named parameter value; its type is inferred from the value unless given."""

    class Type(Enum):
        """A parameter's type, numbered as rcl_interfaces/msg/ParameterType."""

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
        def from_parameter_value(cls, parameter_value: Any) -> Parameter.Type:
            """Return the type of a Python value; TypeError when it has none."""
            # The graph's inference (the one every node's parameters use), with rclpy's errors.
            try:
                return cls(int(GraphParameterType.from_value(parameter_value)))
            except ParameterError:
                if isinstance(parameter_value, (list, tuple, array.array)):
                    raise TypeError(
                        "The given value is not a list of one of the allowed types"
                        f" '{parameter_value}'."
                    ) from None
                raise TypeError(
                    f"The given value is not one of the allowed types '{parameter_value}'."
                ) from None

        def check(self, parameter_value: Any) -> bool:
            """Return whether `parameter_value` is a value of this type."""
            if self is Parameter.Type.NOT_SET:
                return parameter_value is None
            try:
                return Parameter.Type.from_parameter_value(parameter_value) is self or (
                    isinstance(parameter_value, (list, tuple, array.array))
                    and len(parameter_value) == 0
                    and self.value >= Parameter.Type.BYTE_ARRAY.value
                )
            except TypeError:
                return False

    def __init__(self, name: str, type_: Parameter.Type | None = None, value: Any = None) -> None:
        if type_ is None:
            type_ = Parameter.Type.from_parameter_value(value)
        if not isinstance(type_, Parameter.Type):
            raise TypeError(f"type must be an instance of '{Parameter.Type!r}'")
        if not type_.check(value):
            raise ValueError(f"Type '{type_}' and value '{value}' do not agree")
        self._type_ = type_
        self._name = name
        self._value = value

    @property
    def name(self) -> str:
        """Return the parameter's name."""
        return self._name

    @property
    def type_(self) -> Parameter.Type:
        """Return the parameter's type."""
        return self._type_

    @property
    def value(self) -> Any:
        """Return the parameter's value."""
        return self._value

    def __repr__(self) -> str:
        return f"Parameter(name={self._name!r}, type_={self._type_}, value={self._value!r})"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Parameter):
            return NotImplemented
        return (self._name, self._type_, self._value) == (other._name, other._type_, other._value)

    __hash__ = None  # type: ignore[assignment]

    @classmethod
    def from_parameter_msg(cls, param_msg: Any) -> Parameter:
        """Return the parameter an rcl_interfaces/msg/Parameter message holds."""
        type_ = Parameter.Type(param_msg.value.type)
        field = _VALUE_FIELDS.get(type_.value)
        value: Any = getattr(param_msg.value, field) if field else None
        if isinstance(value, array.array) or type(value).__name__ == "ndarray":
            value = list(value)
        if type_ is Parameter.Type.BYTE_ARRAY:
            value = [v if isinstance(v, bytes) else bytes([int(v) & 0xFF]) for v in value]
        return cls(param_msg.name, type_, value)

    def get_parameter_value(self) -> Any:
        """Return the value as an rcl_interfaces/msg/ParameterValue message."""
        msg = _msg_class("ParameterValue")(type=self._type_.value)
        field = _VALUE_FIELDS.get(self._type_.value)
        if field is not None:
            setattr(msg, field, list(self._value) if field.endswith("array_value") else self._value)
        return msg

    def to_parameter_msg(self) -> Any:
        """Return the parameter as an rcl_interfaces/msg/Parameter message."""
        return _msg_class("Parameter")(name=self._name, value=self.get_parameter_value())

    def get_descriptor(self) -> Any:
        """Return a ParameterDescriptor message naming this parameter and its type."""
        return _msg_class("ParameterDescriptor")(name=self._name, type=self._type_.value)

    # -- the mapping onto the graph's parameters ------------------------------------------------

    def _to_graph(self) -> GraphParameter:
        value = self._value
        if isinstance(value, (tuple, array.array)):
            value = list(value)
        return GraphParameter(self._name, value, GraphParameterType(self._type_.value))

    @classmethod
    def _from_graph(cls, parameter: GraphParameter) -> Parameter:
        return cls(parameter.name, Parameter.Type(int(parameter.type)), parameter.value)


def get_parameter_value(string_value: str) -> Any:
    """Return the ParameterValue message a command-line string means (YAML rules)."""
    msg = _msg_class("ParameterValue")()
    try:
        parsed = yaml.safe_load(string_value)
    except yaml.YAMLError:
        parsed = string_value
    kind: Parameter.Type
    if isinstance(parsed, (bool, int, float)):
        kind = Parameter.Type.from_parameter_value(parsed)
    elif isinstance(parsed, list):
        try:
            kind = Parameter.Type.from_parameter_value(parsed)
        except TypeError:
            kind, parsed = Parameter.Type.STRING, string_value
        if kind is Parameter.Type.BYTE_ARRAY:
            kind, parsed = Parameter.Type.STRING, string_value
    else:
        kind = Parameter.Type.STRING
        parsed = parsed if isinstance(parsed, str) else string_value
    msg.type = kind.value
    setattr(msg, _VALUE_FIELDS[kind.value], parsed)
    return msg


def parameter_value_to_python(parameter_value: Any) -> Any:
    """Return the Python value of an rcl_interfaces/msg/ParameterValue (None when NOT_SET)."""
    kind = int(parameter_value.type)
    if kind == 0:
        return None
    field = _VALUE_FIELDS.get(kind)
    if field is None:
        raise RuntimeError(f"unexpected parameter type {kind}")
    value = getattr(parameter_value, field)
    return list(value) if field.endswith("array_value") else value
