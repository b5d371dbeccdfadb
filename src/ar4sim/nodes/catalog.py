"""The executables ar4sim ships, each as (package, executable) → "module:function".

Add one line per executable; `default_registry()` builds the lookup from this list.
"""

from __future__ import annotations

from ar4sim.nodes.registry import Executable, ExecutableRegistry

BUILTIN: tuple[Executable, ...] = (
)


def default_registry() -> ExecutableRegistry:
    """Return a registry holding every executable ar4sim ships."""
    return ExecutableRegistry(BUILTIN)
