"""The exceptions of rclpy, with rclpy's messages.

`InvalidHandle` is what a destroyed node or entity raises when used, as rclpy's extension does.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.rclpy.parameter import Parameter


class InvalidHandle(Exception):
    """An entity (node, publisher, ...) was used after it was destroyed."""


class NotInitializedException(Exception):
    """rclpy was used before `rclpy.init()` (or after `rclpy.shutdown()`)."""

    def __init__(self, message: str | None = None) -> None:
        text = "rclpy.init() has not been called."
        Exception.__init__(self, f"{text} msg:{message}" if message else text)


class NoTypeSupportImportedException(Exception):
    """No type support was imported."""

    def __init__(self) -> None:
        Exception.__init__(self, "no type_support imported")


class NameValidationException(Exception):
    """A topic name, node name or namespace is invalid."""

    def __init__(self, name_type: str, name: str, error_msg: str, invalid_index: int) -> None:
        pointer = " " * invalid_index + "^"
        Exception.__init__(self, f"Invalid {name_type}: {error_msg}:\n  '{name}'\n   {pointer}")


class InvalidNamespaceException(NameValidationException):
    """A namespace is invalid."""

    def __init__(self, name: str, error_msg: str, invalid_index: int) -> None:
        NameValidationException.__init__(self, "namespace", name, error_msg, invalid_index)


class InvalidNodeNameException(NameValidationException):
    """A node name is invalid."""

    def __init__(self, name: str, error_msg: str, invalid_index: int) -> None:
        NameValidationException.__init__(self, "node name", name, error_msg, invalid_index)


class InvalidTopicNameException(NameValidationException):
    """A topic name is invalid."""

    def __init__(self, name: str, error_msg: str, invalid_index: int) -> None:
        NameValidationException.__init__(self, "topic name", name, error_msg, invalid_index)


class InvalidServiceNameException(NameValidationException):
    """A service name is invalid."""

    def __init__(self, name: str, error_msg: str, invalid_index: int) -> None:
        NameValidationException.__init__(self, "service name", name, error_msg, invalid_index)


class ParameterException(Exception):
    """Root of the parameter errors."""

    def __init__(self, error_msg: str, parameters: str | list[str]) -> None:
        Exception.__init__(self, f"{error_msg}: {parameters}")


class ParameterNotDeclaredException(ParameterException):
    """An undeclared parameter was used and the node does not allow that."""

    def __init__(self, parameters: str | list[str]) -> None:
        ParameterException.__init__(self, "Invalid access to undeclared parameter(s)", parameters)


class ParameterAlreadyDeclaredException(ParameterException):
    """A parameter was declared twice."""

    def __init__(self, parameters: str | list[str]) -> None:
        ParameterException.__init__(self, "Parameter(s) already declared", parameters)


class InvalidParameterException(ParameterException):
    """A parameter name is invalid."""

    def __init__(self, parameter_name: str) -> None:
        ParameterException.__init__(self, "Invalid parameter name", parameter_name)


class InvalidParameterTypeException(ParameterException):
    """A parameter's value does not have the declared type."""

    def __init__(self, desired_parameter: Parameter, expected_type: Any) -> None:
        from ar4sim.rclpy.parameter import Parameter

        given = Parameter.Type.from_parameter_value(desired_parameter.value)
        ParameterException.__init__(
            self,
            f"Trying to set parameter '{desired_parameter.name}' to "
            f"'{desired_parameter.value}' of type '{given.name}', expecting type "
            f"'{expected_type}'",
            desired_parameter.name,
        )


class InvalidParameterValueException(ParameterException):
    """A parameter's value was refused by its descriptor or an on-set callback."""

    def __init__(self, parameter: str, value: Any, reason: str) -> None:
        ParameterException.__init__(
            self,
            f"Invalid parameter value ({value}) for parameter. Reason: {reason}",
            parameter,
        )


class ParameterImmutableException(ParameterException):
    """A read-only parameter was modified."""

    def __init__(self, parameter_name: str) -> None:
        ParameterException.__init__(self, "Attempted to modify read-only parameter", parameter_name)


class ParameterUninitializedException(ParameterException):
    """A parameter without a value was read."""

    def __init__(self, parameter_name: str) -> None:
        ParameterException.__init__(
            self, f"The parameter '{parameter_name}' is not initialized", parameter_name
        )


class ROSInterruptException(Exception):
    """An operation was interrupted by `rclpy.shutdown()`."""

    def __init__(self) -> None:
        Exception.__init__(self, "rclpy.shutdown() has been called")
