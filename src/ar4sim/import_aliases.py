"""Import names that resolve to ar4sim modules: the one finder and loader every alias set uses.

`import launch` while a launch file loads and `import rclpy` in a user's node both answer a
foreign name with an ar4sim module that is already importable under its own name. An
`AliasFinder` holds a rule (name → ar4sim module name, or None) and hands out that very module
object, so `launch.actions.Node is ar4sim.launch.actions.Node` and nothing is loaded twice.
This module imports nothing of ar4sim, so that a finder can be put in place at interpreter
start-up for the cost of the standard library.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
from collections.abc import Callable, Sequence
from types import ModuleType

#: Maps an import name to the ar4sim module that answers it, or None where it is not aliased.
TargetRule = Callable[[str], "str | None"]


def prefix_rule(prefixes: dict[str, str], exact: dict[str, str] | None = None) -> TargetRule:
    """Return the rule: `exact` names as given, then `top.rest` → `prefixes[top].rest`."""
    fixed = dict(exact or {})
    tops = dict(prefixes)

    def target_of(name: str) -> str | None:
        if name in fixed:
            return fixed[name]
        top, dot, rest = name.partition(".")
        if top in tops:
            return tops[top] + (dot + rest if dot else "")
        return None

    return target_of


class AliasLoader(importlib.abc.Loader):
    """Hands out the ar4sim module itself instead of creating a new one."""

    def __init__(self, target: str) -> None:
        self.target = target
        self._original_spec: importlib.machinery.ModuleSpec | None = None

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        """Import the target under its own name and return that module."""
        module = importlib.import_module(self.target)
        self._original_spec = module.__spec__
        return module

    def exec_module(self, module: ModuleType) -> None:
        """Give the module back its own spec (the import system stamped the alias's onto it)."""
        # With its own spec, the module keeps importing its submodules under its real name.
        module.__spec__ = self._original_spec


class AliasFinder(importlib.abc.MetaPathFinder):
    """Finds the names `target_of` maps, where the ar4sim module exists, and nothing else.

    `created` records every alias name handed out, so that whoever removes the finder can take
    those names out of `sys.modules` again.
    """

    def __init__(self, target_of: TargetRule) -> None:
        self.target_of = target_of
        self.created: list[str] = []

    def find_spec(
        self,
        fullname: str,
        path: Sequence[str] | None,
        target: ModuleType | None = None,
    ) -> importlib.machinery.ModuleSpec | None:
        """Return a spec that loads the ar4sim module for `fullname`, else None."""
        real = self.target_of(fullname)
        if real is None:
            return None
        try:
            real_spec = importlib.util.find_spec(real)
        except (ImportError, ValueError):
            return None
        if real_spec is None:
            return None
        self.created.append(fullname)
        return importlib.machinery.ModuleSpec(
            fullname,
            AliasLoader(real),
            is_package=real_spec.submodule_search_locations is not None,
        )


def displace(target_of: TargetRule) -> dict[str, ModuleType]:
    """Take every module `target_of` would alias out of `sys.modules`; return them.

    A module of that name imported earlier (a real ROS 2 one) would otherwise win through
    `sys.modules` before any finder is asked.
    """
    names = [name for name in list(sys.modules) if target_of(name) is not None]
    return {name: sys.modules.pop(name) for name in names}


def install(finder: AliasFinder, *, first: bool = True) -> None:
    """Put `finder` into `sys.meta_path`: in front of every other finder, or after them all."""
    if first:
        sys.meta_path.insert(0, finder)
    else:
        sys.meta_path.append(finder)


def remove(finder: AliasFinder, displaced: dict[str, ModuleType]) -> None:
    """Take `finder` and its aliases out again, and put the `displaced` modules back."""
    if finder in sys.meta_path:
        sys.meta_path.remove(finder)
    for name in finder.created:
        sys.modules.pop(name, None)
    finder.created.clear()
    sys.modules.update(displaced)
