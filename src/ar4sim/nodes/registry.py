"""Executables by (package, executable), the way `ros2 run` and launch_ros find them.

An entry names its entry point as "module:function" so that listing executables imports nothing
heavy; the function is loaded only when the executable runs. The function takes a `RunContext` and
returns an exit code. It runs the same way inside a launch's process (embedded: the launch's graph
Context, a thread of its own) and as its own OS process (`ar4sim run`: a Context of its own).
"""

from __future__ import annotations

import importlib
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ar4sim.graph import Context


class UnknownExecutableError(LookupError):
    """No executable of that name in that package (or no such package)."""

    def __str__(self) -> str:
        return str(self.args[0])


@dataclass
class RunContext:
    """What an executable gets when it starts.

    `argv` holds its arguments, `--ros-args …` included, as `ros2 run` passes them; `named_args`
    the `<arg name= value=>` children of an XML `<node>` (the seed's dialect), already validated
    against `Executable.named_args`. The executable spins until `shutdown` is set, then returns.
    It may set `ready` once it is up; a launch counts an embedded node as started when it does
    (or after a short moment without it).
    """

    argv: list[str]
    graph: Context
    shutdown: threading.Event = field(default_factory=threading.Event)
    named_args: dict[str, str] = field(default_factory=dict)
    ready: threading.Event = field(default_factory=threading.Event)
    prepared: Any = None
    """What the executable's `prepare` hook left for its main (None without one)."""


Main = Callable[[RunContext], int]


@dataclass(frozen=True)
class Executable:
    """One runnable program of a package."""

    package: str
    name: str
    target: str
    """Entry point as "module:function"."""
    named_args: tuple[str, ...] = ()
    """Names accepted as `<arg name=… value=…/>` children of an XML `<node>`."""
    description: str = ""
    task: bool = False
    """Runs to completion (a spawner, a spawn into the world): a launch is ready once it exits."""
    prepare: str = ""
    """Optional "module:function" called with the RunContext by whoever starts the run, in the
    order runs are started, before main runs in its thread (spawners take their turn here)."""

    def load(self) -> Main:
        """Import and return the entry point."""
        return _load(self.target)

    def prepare_run(self, run: RunContext) -> None:
        """Call the `prepare` hook with `run`, where there is one."""
        if self.prepare:
            _load(self.prepare)(run)


def _load(target: str) -> Main:
    module_name, _, func_name = target.partition(":")
    module = importlib.import_module(module_name)
    func: Main = getattr(module, func_name)
    return func


class ExecutableRegistry:
    """A lookup table of executables, built once from an explicit list (nothing global)."""

    def __init__(self, entries: Iterable[Executable] = ()) -> None:
        self._entries: dict[tuple[str, str], Executable] = {}
        for entry in entries:
            self.register(entry)

    def register(self, entry: Executable) -> None:
        """Add `entry`; a second entry of the same (package, name) is an error."""
        key = (entry.package, entry.name)
        if key in self._entries:
            raise ValueError(
                f"executable '{entry.name}' of package '{entry.package}' registered twice"
            )
        self._entries[key] = entry

    def get(self, package: str, name: str) -> Executable:
        """Return the entry, or raise UnknownExecutableError listing what `package` offers."""
        try:
            return self._entries[(package, name)]
        except KeyError:
            offered = self.executables(package)
            if offered:
                raise UnknownExecutableError(
                    f"package '{package}' has no executable '{name}'; it offers: "
                    + ", ".join(offered)
                ) from None
            raise UnknownExecutableError(
                f"no package '{package}' with executables; known packages: "
                + ", ".join(self.packages())
            ) from None

    def packages(self) -> list[str]:
        """Return the names of the packages that have executables, sorted."""
        return sorted({pkg for pkg, _ in self._entries})

    def executables(self, package: str) -> list[str]:
        """Return the executable names of `package`, sorted."""
        return sorted(name for pkg, name in self._entries if pkg == package)

    def __contains__(self, key: object) -> bool:
        return key in self._entries

    def __iter__(self):  # type: ignore[no-untyped-def]
        return iter(self._entries.values())
