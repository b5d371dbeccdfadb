"""Errors of the messages layer: one root, one subclass per way a message can go wrong."""

from __future__ import annotations


class MessageError(Exception):
    """Root of every error raised by :mod:`ar4sim.msgs`."""


class UnknownTypeError(MessageError, KeyError):
    """A type name that the store does not hold."""

    def __init__(self, name: str, suggestions: tuple[str, ...] = (), detail: str = "") -> None:
        self.name = name
        self.suggestions = suggestions
        text = f"unknown interface type {name!r}"
        if detail:
            text += f" ({detail})"
        if suggestions:
            text += "; closest known: " + ", ".join(suggestions)
        else:
            text += "; names look like 'std_msgs/msg/String' (see TypeStore.names())"
        super().__init__(text)

    def __str__(self) -> str:
        # KeyError quotes its argument; a sentence reads better.
        return str(self.args[0])


class FieldError(MessageError, ValueError):
    """A field value that does not fit the message type: unknown name or wrong type."""

    def __init__(self, path: str, type_name: str, problem: str) -> None:
        self.path = path
        self.type_name = type_name
        self.problem = problem
        where = f"field {path!r} of {type_name}" if path else type_name
        super().__init__(f"{where}: {problem}")


class NotAMessageError(MessageError, TypeError):
    """A value given where a message (a store dataclass with ``__msgtype__``) belongs."""


class SerializationError(MessageError, ValueError):
    """A message that cannot be written as CDR."""


class DeserializationError(MessageError, ValueError):
    """Bytes that are not a valid CDR payload of the requested type."""


class DefinitionError(MessageError):
    """An interface definition file (.msg, .srv, .action) that cannot be parsed or registered."""
