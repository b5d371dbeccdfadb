"""The executables ar4sim ships, each as (package, executable) → "module:function".

Add one line per executable; `default_registry()` builds the lookup from this list.
"""

from __future__ import annotations

from ar4sim.nodes.registry import Executable, ExecutableRegistry

BUILTIN: tuple[Executable, ...] = (
    Executable("ar4sim_testing", "idle", "ar4sim.launch.testing.idle:main",
               named_args=("label",), description="wait for shutdown (launch tests, bench)"),
    Executable("ar4sim_testing", "echo", "ar4sim.launch.testing.echo:main",
               named_args=("greeting", "count"), description="print argv and named args as JSON"),
)


def default_registry() -> ExecutableRegistry:
    """Return a registry holding every executable ar4sim ships."""
    return ExecutableRegistry(BUILTIN)
