"""ROS 2 message types, CDR, type hashes and YAML conversion.

``default_store()`` holds every ROS 2 Jazzy interface the system uses; messages are rosbags
dataclasses, written and read as the CDR bytes rmw sends.
"""

from .descriptors import ActionType, ServiceType
from .errors import (
    DefinitionError,
    DeserializationError,
    FieldError,
    MessageError,
    NotAMessageError,
    SerializationError,
    UnknownTypeError,
)
from .store import TypeStore, default_store
from .yaml import fill_message, to_dict, to_yaml

__all__ = [
    "ActionType",
    "DefinitionError",
    "DeserializationError",
    "FieldError",
    "MessageError",
    "NotAMessageError",
    "SerializationError",
    "ServiceType",
    "TypeStore",
    "UnknownTypeError",
    "default_store",
    "fill_message",
    "to_dict",
    "to_yaml",
]
