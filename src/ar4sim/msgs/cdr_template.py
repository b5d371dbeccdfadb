"""CDR for a publisher whose messages keep their shape: patch the numbers into the last bytes.

A controller publishes the same message again and again: the joint and interface names, the
frame ids and every sequence length stay, only numbers change (stamps, positions, values).
rosbags' serializer writes the whole message each time, names included, which costs
DynamicJointState 35-40 µs. A `ShapeEncoder` serializes the first message with the store,
then writes Python code for that shape: it checks that every string and every length is what it
was (cheap C-level comparisons) and packs the numbers at their offsets into a copy of the
bytes. Where the check fails (a name changed, a sequence grew), that message goes through the
store and becomes the new shape; a type whose shape keeps changing goes back to the store for
good. The encoder proves each shape before using it: the generated code, run on the message
the shape was taken from, must give the store's bytes exactly, or the type is not templated.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ar4sim.msgs.store import TypeStore

# rosbags' names of the primitive types → (struct code, size in bytes).
_PRIMITIVES: dict[str, tuple[str, int]] = {
    "bool": ("?", 1), "byte": ("B", 1), "char": ("B", 1), "octet": ("B", 1),
    "int8": ("b", 1), "uint8": ("B", 1), "int16": ("h", 2), "uint16": ("H", 2),
    "int32": ("i", 4), "uint32": ("I", 4), "int64": ("q", 8), "uint64": ("Q", 8),
    "float32": ("f", 4), "float64": ("d", 8),
}
_NUMPY = {"?": "?", "B": "u1", "b": "i1", "h": "<i2", "H": "<u2", "i": "<i4", "I": "<u4",
          "q": "<i8", "Q": "<u8", "f": "<f4", "d": "<f8"}
# Node types of rosbags' field definitions (rosbags.interfaces.Nodetype).
_BASE, _NAME, _ARRAY, _SEQUENCE = 1, 2, 3, 4
_HEADER = 4
"""The encapsulation header before the CDR body: offsets align from after it."""

MAX_TEMPLATE_BYTES = 64 * 1024
"""Messages larger than this (images, descriptions) go to the store: there the time is in
copying the bytes, which the store does once and a template would do three times."""

MAX_RESHAPES = 20
"""Shapes an encoder takes before it leaves a type to the store (its messages keep changing)."""


class _Unsupported(Exception):
    """A field this encoder does not template (wstring, bounded strings); the store keeps it."""


def _numbers(value: Any, dtype: str, count: int) -> bytes:
    """Return `count` numbers of `value` as little-endian `dtype` bytes; ValueError otherwise."""
    if type(value) is np.ndarray and value.dtype == dtype:
        data = value.tobytes()
    elif isinstance(value, (bytes, bytearray, memoryview)):
        data = np.frombuffer(value, dtype=np.uint8).astype(dtype).tobytes()
    else:
        data = np.asarray(value, dtype=dtype).tobytes()
    if len(data) != count * np.dtype(dtype).itemsize:
        raise ValueError("a numeric sequence changed its length")
    return data


class _Shape:
    """Generated code that encodes messages of one shape; built from one message."""

    def __init__(self, definitions: dict[str, Any], name: str, msg: Any, data: bytes) -> None:
        self._defs = definitions
        self._lines: list[str] = []
        self._consts: list[Any] = []
        self._structs: dict[str, struct.Struct] = {}
        self._pos = 0
        self._depth = 0
        self._walk("m", name, msg, 1)
        if self._pos + _HEADER != len(data):
            raise _Unsupported(f"offsets end at {self._pos + _HEADER}, message has {len(data)}")
        namespace: dict[str, Any] = {"C": self._consts, "_numbers": _numbers, "len": len,
                                     "_Mismatch": _Mismatch,
                                     "list": list, "bytearray": bytearray, "bytes": bytes}
        namespace.update({f"S_{ord(code)}": s for code, s in self._structs.items()})
        body = "\n".join("    " + line for line in self._lines) or "    pass"
        source = (f"def encode(m, template):\n    b = bytearray(template)\n{body}\n"
                  "    return bytes(b)\n")
        exec(compile(source, f"<cdr shape of {name}>", "exec"), namespace)  # noqa: S102
        self._encode: Callable[[Any, bytes], bytes] = namespace["encode"]
        self.template = data
        # Proof: the code must give the store's bytes for the message the shape came from.
        if self.encode(msg) != data:
            raise _Unsupported("the generated code does not reproduce the store's bytes")

    def encode(self, msg: Any) -> bytes | None:
        """Return `msg`'s CDR bytes, or None where its shape differs from this one."""
        try:
            return self._encode(msg, self.template)
        except (_Mismatch, ValueError, TypeError, IndexError, AttributeError, struct.error):
            return None

    # -- code generation ------------------------------------------------------------------------
    def _align(self, size: int) -> None:
        self._pos += (-self._pos) % size

    def _const(self, value: Any) -> int:
        self._consts.append(value)
        return len(self._consts) - 1

    def _guard(self, expr: str, value: Any) -> None:
        self._lines.append(f"if {expr} != C[{self._const(value)}]: raise _Mismatch")

    def _var(self, expr: str) -> str:
        """Bind `expr` to a fresh local name so that nested fields are looked up once."""
        self._depth += 1
        name = f"v{self._depth}"
        self._lines.append(f"{name} = {expr}")
        return name

    def _scalar(self, expr: str, code: str) -> None:
        size = _PRIMITIVES_BY_CODE[code]
        self._align(size)
        self._structs.setdefault(code, struct.Struct("<" + code))
        self._lines.append(f"S_{ord(code)}.pack_into(b, {_HEADER + self._pos}, {expr})")
        self._pos += size

    def _string(self, expr: str, value: Any) -> None:
        if not isinstance(value, str):
            raise _Unsupported("a string field holds no str")
        self._guard(expr, value)
        self._align(4)
        self._pos += 4 + len(value.encode()) + 1

    def _numbers_field(self, expr: str, code: str, count: int, with_length: bool) -> None:
        size = _PRIMITIVES_BY_CODE[code]
        if with_length:
            self._align(4)
            self._pos += 4
        if count:
            self._align(size)
            start = _HEADER + self._pos
            self._lines.append(
                f"b[{start}:{start + count * size}] = _numbers({expr}, {_NUMPY[code]!r}, {count})"
            )
            self._pos += count * size
        elif with_length:
            self._lines.append(f"if len({expr}) != 0: raise _Mismatch")

    def _walk(self, expr: str, name: str, msg: Any, top: int = 0) -> None:
        _, fields = self._defs[name]
        base = expr if top else self._var(expr)
        for field, (node, desc) in fields:
            self._field(f"{base}.{field}", node, desc, getattr(msg, field))

    def _field(self, expr: str, node: int, desc: Any, value: Any) -> None:
        if node == _BASE:
            kind, bound = desc
            if kind == "string":
                if bound:
                    raise _Unsupported("bounded string")
                self._string(expr, value)
            elif kind in _PRIMITIVES:
                self._scalar(expr, _PRIMITIVES[kind][0])
            else:
                raise _Unsupported(kind)
        elif node == _NAME:
            self._walk(expr, desc, value)
        elif node in (_ARRAY, _SEQUENCE):
            (inner_node, inner), _length = desc
            count = len(value)
            sequence = node == _SEQUENCE
            if inner_node == _BASE and inner[0] in _PRIMITIVES:
                self._numbers_field(expr, _PRIMITIVES[inner[0]][0], count, sequence)
                return
            local = self._var(expr)
            self._lines.append(f"if len({local}) != {count}: raise _Mismatch")
            if sequence:
                self._align(4)
                self._pos += 4
            if inner_node == _BASE and inner[0] == "string" and not inner[1]:
                # A whole list of names at once: one comparison in C.
                if not all(isinstance(item, str) for item in value):
                    raise _Unsupported("a string sequence holds more than str")
                self._lines.append(f"if list({local}) != C[{self._const(list(value))}]: "
                                   "raise _Mismatch")
                for item in value:
                    self._align(4)
                    self._pos += 4 + len(item.encode()) + 1
            elif inner_node == _NAME:
                for index, item in enumerate(value):
                    self._walk(f"{local}[{index}]", inner, item)
            else:
                raise _Unsupported(f"sequence of {inner}")
        else:
            raise _Unsupported(f"node type {node}")


class _Mismatch(Exception):
    """The message's shape is not the template's."""


_PRIMITIVES_BY_CODE = {code: size for code, size in _PRIMITIVES.values()}


class ShapeEncoder:
    """Encodes messages of one type, fast while they keep the shape of the one before.

    Calling it returns the same bytes as `store.serialize(msg, name)` (with the 4-byte header).
    One per publisher: a publisher's messages share a shape, another publisher's may not.
    """

    def __init__(self, store: TypeStore, name: str) -> None:
        self._store = store
        self.name = name
        self._shape: _Shape | None = None
        self._enabled = True
        self.reshapes = 0
        self.fast = 0

    def __call__(self, msg: Any) -> bytes:
        """Return `msg` as CDR with its 4-byte header, as `store.serialize` does."""
        shape = self._shape
        if shape is not None:
            data = shape.encode(msg)
            if data is not None:
                self.fast += 1
                return data
        data = self._store.serialize(msg, self.name)
        if self._enabled:
            self._reshape(msg, data)
        return data

    def _reshape(self, msg: Any, data: bytes) -> None:
        self.reshapes += 1
        if self.reshapes > MAX_RESHAPES or len(data) > MAX_TEMPLATE_BYTES:
            self._enabled, self._shape = False, None
            return
        try:
            self._shape = _Shape(self._store.field_definitions(), self.name, msg, data)
        except Exception:  # noqa: BLE001 - any failure to template (unsupported field, a name
            # that is no identifier, a proof that fails) leaves the type to the store, always.
            self._enabled, self._shape = False, None
