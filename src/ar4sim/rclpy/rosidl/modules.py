"""Interface packages as Python modules: ``sensor_msgs``, ``sensor_msgs.msg``, ``..._joint_state``.

A finder on ``sys.meta_path`` answers every package of a store, the kinds it has (``msg``,
``srv``, ``action``) and rosidl's module per interface. A kind's module makes a class when it
is first asked for it, so ``from sensor_msgs.msg import JointState`` makes JointState (and the
types its fields hold), not the whole package; ``dir()`` lists what it offers, as rosidl's
``__init__`` would. Packages the store does not know are left to the rest of ``sys.meta_path``.
"""

from __future__ import annotations

import difflib
import sys
import threading
from collections.abc import Sequence
from importlib.abc import Loader, MetaPathFinder
from importlib.machinery import ModuleSpec
from types import ModuleType
from typing import Any

from ar4sim.msgs.names import split_name
from ar4sim.msgs.store import TypeStore

from .names import snake_case
from .registry import InterfaceRegistry, registry_of

# How many close names an unknown one is answered with, and how alike they must be.
_SUGGESTIONS = 3
_CUTOFF = 0.6


class _Kind:
    """One kind folder of a package: the names its module exports and its per-type modules."""

    def __init__(self, package: str, kind: str, interfaces: Sequence[str], store: TypeStore):
        self.module = f"{package}.{kind}"
        # rosidl's __init__ of msg exports each message; of srv each service and its
        # request, response and event; of action each action.
        self.exports: dict[str, str] = {}
        self.submodules: dict[str, str] = {}
        for name in interfaces:
            base = split_name(name).base
            self.exports[base] = name
            if kind == "srv":
                service = store.service(name)
                for part in (service.event, service.request, service.response):
                    self.exports[split_name(part).base] = part
            self.submodules["_" + snake_case(base)] = name


class InterfaceFinder(MetaPathFinder, Loader):
    """Finds and loads the interface packages of one store; see :func:`install_interface_finder`."""

    def __init__(self, store: TypeStore) -> None:
        self.registry: InterfaceRegistry = registry_of(store)
        listed: dict[str, dict[str, list[str]]] = {}
        for name in store.names():
            package, kind, _ = split_name(name)
            listed.setdefault(package, {}).setdefault(kind, []).append(name)
        self._packages = {
            package: {kind: _Kind(package, kind, names, store) for kind, names in kinds.items()}
            for package, kinds in listed.items()
        }
        #: Modules this finder made, by name, for :func:`remove_interface_finder`.
        self.created: dict[str, ModuleType] = {}
        self._lock = threading.Lock()

    def __repr__(self) -> str:
        return f"<{type(self).__name__} of {len(self._packages)} interface packages>"

    @property
    def packages(self) -> tuple[str, ...]:
        """Return the interface packages this finder answers, sorted."""
        return tuple(sorted(self._packages))

    # -- finding ----------------------------------------------------------------------------

    def find_spec(
        self, fullname: str, path: Sequence[str] | None = None, target: ModuleType | None = None
    ) -> ModuleSpec | None:
        """Return the spec of an interface package, kind or type module; None for others."""
        parts = fullname.split(".")
        kinds = self._packages.get(parts[0])
        if kinds is None or len(parts) > 3:
            return None
        if len(parts) == 1:
            return self._spec(fullname, package=True)
        kind = kinds.get(parts[1])
        if kind is None:
            return None
        if len(parts) == 2:
            return self._spec(fullname, package=True)
        if parts[2] in kind.submodules:
            return self._spec(fullname, package=False)
        if not parts[2].startswith("_"):
            # ``from pkg.msg import Name`` comes here only for a name the module lacks;
            # Python's own message would not say what the package has.
            raise ImportError(_unknown_text(kind, parts[2], "cannot import name"),
                              name=kind.module)
        return None

    def _spec(self, fullname: str, *, package: bool) -> ModuleSpec:
        """Return the spec of a module this finder loads (a package has no folder)."""
        return ModuleSpec(fullname, self, is_package=package)

    # -- loading ----------------------------------------------------------------------------

    def create_module(self, spec: ModuleSpec) -> ModuleType | None:
        """Let the import system make the module (a plain one)."""
        return None

    def exec_module(self, module: ModuleType) -> None:
        """Fill an interface module: kind modules lazily, type modules with their classes."""
        parts = module.__name__.split(".")
        if len(parts) == 2:
            self._fill_kind(module, self._packages[parts[0]][parts[1]])
        elif len(parts) == 3:
            interface = self._packages[parts[0]][parts[1]].submodules[parts[2]]
            for name in self.registry.members(interface):
                cls = self.registry.get(name)
                module.__dict__[cls.__name__] = cls
                module.__dict__[type(cls).__name__] = type(cls)
        with self._lock:
            self.created[module.__name__] = module

    def _fill_kind(self, module: ModuleType, kind: _Kind) -> None:
        """Give a kind's module the attribute hooks that make its classes on first use."""
        registry = self.registry
        namespace = module.__dict__

        def __getattr__(attribute: str) -> Any:
            name = kind.exports.get(attribute)
            if name is None:
                raise AttributeError(
                    _unknown_text(kind, attribute, "has no attribute"), name=attribute,
                    obj=module,
                )
            cls = registry.get(name)
            namespace[attribute] = cls  # later reads find it without this hook
            return cls

        def __dir__() -> list[str]:
            return sorted(set(namespace) | set(kind.exports))

        namespace["__getattr__"] = __getattr__
        namespace["__dir__"] = __dir__


def _unknown_text(kind: _Kind, attribute: str, verb: str) -> str:
    """Return the message for a name a kind's module lacks, with the closest names it has."""
    close = difflib.get_close_matches(attribute, kind.exports, n=_SUGGESTIONS, cutoff=_CUTOFF)
    text = (
        f"cannot import name {attribute!r} from {kind.module!r}"
        if verb == "cannot import name"
        else f"module {kind.module!r} has no attribute {attribute!r}"
    )
    if close:
        return text + "; closest: " + ", ".join(close)
    return text + f" (it has {len(kind.exports)} types; see dir({kind.module}))"


def install_interface_finder(store: TypeStore | None = None) -> InterfaceFinder:
    """Put a finder of ``store``'s interface packages first on ``sys.meta_path``; return it.

    ``store`` None means the default store. Remove it with :func:`remove_interface_finder`.
    """
    if store is None:
        from ar4sim.msgs.store import default_store

        store = default_store()
    finder = InterfaceFinder(store)
    sys.meta_path.insert(0, finder)
    return finder


def remove_interface_finder(finder: InterfaceFinder) -> None:
    """Take ``finder`` off ``sys.meta_path`` and drop the modules it made from ``sys.modules``.

    The classes stay what they are: a later finder of the same store offers the same ones.
    """
    if finder in sys.meta_path:
        sys.meta_path.remove(finder)
    with finder._lock:
        created = dict(finder.created)
        finder.created.clear()
    for name, module in created.items():
        if sys.modules.get(name) is module:
            del sys.modules[name]
    # A package keeps its imported submodules as attributes; a later import starts afresh.
    for name in created:
        parent, _, child = name.rpartition(".")
        if parent in created and getattr(created[parent], child, None) is created[name]:
            delattr(created[parent], child)


__all__ = ["InterfaceFinder", "install_interface_finder", "remove_interface_finder"]
