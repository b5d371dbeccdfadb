"""Message classes made from their definitions when first used, as rosbags itself writes them.

A class is the dataclass rosbags' code generator writes for the definition (the code rosbags'
Jazzy tables and ``Typestore.register`` run), so fields, constants, ``__msgtype__`` and the
generated methods are theirs. One class per distinct definition per process: stores that
share a type share its class, as they share rosbags' Jazzy classes. Classes live in this module
for pickle: ``ar4sim.msgs.classes.std_msgs__msg__Header`` is the default store's class.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping
from typing import Any

from rosbags.typesys.codegen import generate_python_code

from .names import KINDS

# Generated source → its class. Keyed by the source, which the definition fully decides.
_CLASSES: dict[str, type] = {}
_LOCK = threading.Lock()


def message_class(name: str, definition: tuple[Any, Any]) -> type:
    """Return the rosbags dataclass of message type ``name`` with ``(constants, fields)``."""
    source = generate_python_code({name: definition})
    found = _CLASSES.get(source)
    if found is not None:
        return found
    with _LOCK:
        found = _CLASSES.get(source)
        if found is None:
            # The dataclass decorator looks names in an annotation up in the class's module;
            # this module, like rosbags' generated ones, does not hold ``ClassVar`` at run time,
            # so constants and ``__msgtype__`` become the same defaulted fields as in rosbags.
            namespace: dict[str, Any] = {"__name__": __name__}
            exec(compile(source, f"<ar4sim message {name}>", "exec"), namespace)
            found = namespace[name.replace("/", "__")]
            _CLASSES[source] = found
    return found


def __getattr__(attribute: str) -> type:
    """Return the default store's class named ``attribute``, as pickle looks classes up."""
    parts = attribute.split("__")
    # Only a class name builds the store: import machinery and tools probe dunder names.
    if len(parts) == 3 and all(parts) and parts[1] in KINDS and not attribute.startswith("_"):
        from .store import default_store

        store = default_store()
        name = "/".join(parts)
        if name in store and store.kind(name) == "msg":
            return store.message(name)
    raise AttributeError(f"module {__name__!r} has no attribute {attribute!r}")


def make_class(definitions: Mapping[str, tuple[Any, Any]], name: str) -> type:
    """Return the class of ``name`` from a store's ``definitions`` (a store's class maker)."""
    return message_class(name, definitions[name])
