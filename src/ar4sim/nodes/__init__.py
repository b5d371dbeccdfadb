"""The executables a launch file names, registered by (package, executable)."""

from ar4sim.nodes.catalog import default_registry
from ar4sim.nodes.registry import Executable, ExecutableRegistry, RunContext, UnknownExecutableError

__all__ = [
    "Executable",
    "ExecutableRegistry",
    "RunContext",
    "UnknownExecutableError",
    "default_registry",
]
