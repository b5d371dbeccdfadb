"""Make `import launch`, `launch_ros` and friends resolve to ar4sim.launch while a launch runs.

A ROS 2 launch file imports `launch.actions`, `launch_ros.actions` and so on. While ar4sim loads
and runs such a file, a meta-path finder at the front of `sys.meta_path` answers those names
with the ar4sim modules of the same role (`launch.X` is `ar4sim.launch.X`, `launch_ros.X` is
`ar4sim.launch.launch_ros.X`). Nothing else is shadowed, and when the outermost `with` ends the
finder and every alias it put into `sys.modules` are removed again. `ament_index_python` needs
no alias: ar4sim ships a real package of that name that answers from its own package index.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from types import ModuleType

_PREFIXES = {
    "launch": "ar4sim.launch",
    "launch_ros": "ar4sim.launch.launch_ros",
}
_EXACT = {
    "launch_xml": "ar4sim.launch.launch_description_sources",
    "launch_xml.launch_description_sources": "ar4sim.launch.launch_description_sources",
    "launch_yaml": "ar4sim.launch.launch_description_sources",
    "launch_yaml.launch_description_sources": "ar4sim.launch.launch_description_sources",
}


def target_of(name: str) -> str | None:
    """Return the ar4sim module that answers import `name`, or None if it is not aliased."""
    if name in _EXACT:
        return _EXACT[name]
    top, dot, rest = name.partition(".")
    if top in _PREFIXES:
        return _PREFIXES[top] + (dot + rest if dot else "")
    return None


class _AliasLoader(importlib.abc.Loader):
    """Hands out the already-imported ar4sim module instead of creating a new one."""

    def __init__(self, target: str) -> None:
        self.target = target
        self._module: ModuleType | None = None

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        self._module = importlib.import_module(self.target)
        self._original_spec = self._module.__spec__
        return self._module

    def exec_module(self, module: ModuleType) -> None:
        # The import system stamps the alias spec onto the module; give it back its own, so
        # that the module keeps importing its submodules under its real name.
        module.__spec__ = self._original_spec


class _AliasFinder(importlib.abc.MetaPathFinder):
    """Finds the aliased names and nothing else."""

    def __init__(self) -> None:
        self.created: list[str] = []

    def find_spec(
        self,
        fullname: str,
        path: Sequence[str] | None,
        target: ModuleType | None = None,
    ) -> importlib.machinery.ModuleSpec | None:
        real = target_of(fullname)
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
            _AliasLoader(real),
            is_package=real_spec.submodule_search_locations is not None,
        )


@contextmanager
def ros_launch_aliases() -> Iterator[None]:
    """Answer `launch`, `launch_ros` (and launch_xml, launch_yaml) with ar4sim inside the block.

    Blocks nest: only the outermost one installs and removes the finder. The finder itself, in
    `sys.meta_path`, is the only record of that, so this module keeps no state of its own.
    """
    if any(isinstance(finder, _AliasFinder) for finder in sys.meta_path):
        yield
        return
    finder = _AliasFinder()
    # A real ROS 2 `launch` imported earlier would win through sys.modules; set it aside.
    displaced = {
        name: sys.modules.pop(name) for name in list(sys.modules) if target_of(name) is not None
    }
    sys.meta_path.insert(0, finder)
    try:
        yield
    finally:
        sys.meta_path.remove(finder)
        for name in finder.created:
            sys.modules.pop(name, None)
        sys.modules.update(displaced)
