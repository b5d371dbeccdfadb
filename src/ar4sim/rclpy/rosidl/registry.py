"""The rosidl-style classes of one store: made on first use, one per type, with their converters.

A class is made with the classes of the types its fields hold, and its converters with theirs;
nothing else of its package is touched. Classes keep a reference to their registry
(``__interface_registry__``), so a message finds its converters without a search.
"""

from __future__ import annotations

import dataclasses
import threading
import weakref
from collections.abc import Callable
from typing import Any

from ar4sim.msgs.names import split_name
from ar4sim.msgs.store import TypeStore

from . import classes
from .convert import (
    Converter,
    copy_converter,
    field_reader,
    from_store_converter,
    to_store_converter,
)
from .definition import EMPTY_STRUCTURE_REQUIRED_MEMBER_NAME
from .fields import Field, make_field
from .names import module_name

# One registry per store, for as long as the store lives: a type's class must be the same
# object however it is reached (a module's attribute, interface_class, a message's type).
_REGISTRIES: weakref.WeakKeyDictionary[TypeStore, InterfaceRegistry] = (
    weakref.WeakKeyDictionary()
)
_REGISTRIES_LOCK = threading.Lock()


def registry_of(store: TypeStore) -> InterfaceRegistry:
    """Return the registry of ``store``'s classes, made on first use."""
    registry = _REGISTRIES.get(store)
    if registry is None:
        with _REGISTRIES_LOCK:
            registry = _REGISTRIES.get(store)
            if registry is None:
                registry = InterfaceRegistry(store)
                _REGISTRIES[store] = registry
    return registry


class InterfaceRegistry:
    """Classes of message, service and action types of one store, and their converters."""

    def __init__(self, store: TypeStore) -> None:
        self.store = store
        self._classes: dict[str, type] = {}
        self._fields: dict[str, tuple[Field, ...]] = {}
        self._to_store: dict[type, Converter] = {}
        self._from_store: dict[type, Converter] = {}
        self._copy: dict[type, Converter] = {}
        # Re-entrant: a class is made with the classes of its fields.
        self._lock = threading.RLock()

    # -- classes ----------------------------------------------------------------------------

    def get(self, name: str) -> type:
        """Return the class of type ``name``; UnknownTypeError for a name the store lacks."""
        found = self._classes.get(name)
        if found is not None:
            return found
        kind = self.store.kind(name)  # raises for an unknown name, with the closest known
        with self._lock:
            found = self._classes.get(name)
            if found is None:
                make: Callable[[str], type] = {
                    "msg": self._message, "srv": self._service, "action": self._action
                }[kind]
                found = make(name)
                found.__interface_registry__ = self  # type: ignore[attr-defined]
                self._classes[name] = found
        return found

    def fields(self, name: str) -> tuple[Field, ...]:
        """Return the fields of message type ``name``, as rosidl sees them."""
        found = self._fields.get(name)
        if found is None:
            described = self.store.type_description(name).type_description.fields
            written = {item.name for item in described if item.default_value}
            found = tuple(
                make_field(fname, desc, fname in written)
                for fname, desc in self.store.fields(name)
            )
            self._fields[name] = found
        return found

    def _message(self, name: str) -> type:
        """Make the class of message type ``name``."""
        fields = self.fields(name)
        nested = {i: self.get(f.message) for i, f in enumerate(fields) if f.message}
        defaults: dict[int, Callable[[], Any]] = {}
        if any(f.has_default for f in fields):
            prototype = self.store.new(name)
            for index, field in enumerate(fields):
                if field.has_default:
                    defaults[index] = _default_maker(field, getattr(prototype, field.key))
        return classes.message_class(
            name,
            module_name(self.store, name),
            split_name(name).base,
            fields,
            self.store.constants(name),
            nested,
            defaults,
        )

    def _service(self, name: str) -> type:
        """Make the class of service type ``name`` (a .srv or an action's own service)."""
        service = self.store.service(name)
        return classes.service_class(
            name,
            module_name(self.store, name),
            split_name(name).base,
            self.get(service.request),
            self.get(service.response),
            self.get(service.event),
        )

    def _action(self, name: str) -> type:
        """Make the class of action type ``name``."""
        action = self.store.action(name)
        parts = {
            "Goal": self.get(action.goal),
            "Result": self.get(action.result),
            "Feedback": self.get(action.feedback),
            "SendGoalService": self.get(action.send_goal.name),
            "GetResultService": self.get(action.get_result.name),
            "FeedbackMessage": self.get(action.feedback_message),
            "CancelGoalService": self.get(action.cancel_goal.name),
            "GoalStatusMessage": self.get(action.status),
        }
        return classes.action_class(
            name, module_name(self.store, name), split_name(name).base, parts
        )

    def members(self, name: str) -> tuple[str, ...]:
        """Return the types rosidl's module of interface ``name`` defines, the interface last."""
        kind = self.store.kind(name)
        if kind == "srv":
            service = self.store.service(name)
            return (service.request, service.response, service.event, name)
        if kind == "action":
            action = self.store.action(name)
            parts: list[str] = [action.goal, action.result, action.feedback]
            for service in (action.send_goal, action.get_result):
                parts += [service.request, service.response, service.event, service.name]
            return (*parts, action.feedback_message, name)
        return (name,)

    # -- converters -------------------------------------------------------------------------

    def to_store_converter(self, cls: type) -> Converter:
        """Return the converter of ``cls`` messages to this store's (``cls`` of any registry)."""
        found = self._to_store.get(cls)
        if found is None:
            name: str = cls.__interface_type__  # type: ignore[attr-defined]
            fields = self.fields(name)
            own = self.get(name)
            # A message's fields hold classes of its own registry, whose layout is the same.
            nested = {
                i: self.to_store_converter(_nested_class(own, f)) for i, f in enumerate(fields)
                if f.message
            }
            store_class = self.store.message(name)
            names = {f.name for f in dataclasses.fields(store_class)}  # type: ignore[arg-type]
            placeholder = (
                EMPTY_STRUCTURE_REQUIRED_MEMBER_NAME
                if EMPTY_STRUCTURE_REQUIRED_MEMBER_NAME in names else None
            )
            found = to_store_converter(store_class, fields, nested, placeholder)
            self._to_store[cls] = found
        return found

    def from_store_converter(self, cls: type) -> Converter:
        """Return the converter of store messages to ``cls``, a class of this registry."""
        found = self._from_store.get(cls)
        if found is None:
            fields = self.fields(cls.__interface_type__)  # type: ignore[attr-defined]
            nested = {
                i: self.from_store_converter(_nested_class(cls, f))
                for i, f in enumerate(fields) if f.message
            }
            found = from_store_converter(cls, fields, nested, classes.check_fields_default())
            self._from_store[cls] = found
        return found

    def copy_converter(self, cls: type) -> Converter:
        """Return the function copying ``cls`` messages, a class of this registry."""
        found = self._copy.get(cls)
        if found is None:
            fields = self.fields(cls.__interface_type__)  # type: ignore[attr-defined]
            nested = {
                i: self.copy_converter(_nested_class(cls, f))
                for i, f in enumerate(fields) if f.message
            }
            found = copy_converter(cls, fields, nested)
            self._copy[cls] = found
        return found


def _nested_class(cls: type, field: Field) -> type:
    """Return the class of the messages ``field`` of ``cls`` holds."""
    registry: InterfaceRegistry = cls.__interface_registry__  # type: ignore[attr-defined]
    return registry.get(field.message)  # type: ignore[arg-type]


def _default_maker(field: Field, value: Any) -> Callable[[], Any]:
    """Return a function making a fresh copy of a field's written default."""
    read = field_reader(field)

    def make() -> Any:
        return read(value)

    return make
