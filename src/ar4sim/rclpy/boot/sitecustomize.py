"""Start-up hook of the `ar4sim env` route: `import rclpy` in any Python of that shell uses ar4sim.

`ar4sim env` puts this folder on PYTHONPATH, so the interpreter runs this file as it starts.
Start-up must stay as cheap as for a plain `python`, and most programs never import rclpy: so
this puts a trigger into `sys.meta_path` and nothing else, and only when a name the layer answers
is imported does it load ar4sim and install the aliases (`ar4sim.rclpy.aliases`), which then
answer that import and every later one. The trigger goes after every other finder, so a real
rclpy or interface package on the path is found first; with `AR4SIM_RCLPY=ar4sim` it goes in
front. Then the next `sitecustomize` on the path (a system's own) runs, as it would without us.
"""

from __future__ import annotations

import importlib.machinery
import os
import sys

# Every interpreter of the shell runs this file: it imports only what start-up has already
# loaded (importlib.abc alone would double a bare `python -c pass`), and its types for mypy.
TYPE_CHECKING = False
if TYPE_CHECKING:
    from collections.abc import Sequence
    from types import ModuleType

# The top-level names `ar4sim.rclpy.aliases` answers besides interface packages (its
# ALIASED_TOPS; a test keeps the two equal). Spelt out here so that start-up imports no ar4sim.
_TOPS = ("rclpy", "tf2_ros", "tf2_geometry_msgs")
# How ROS 2 interface packages are named; a user's package of another name is recognised by
# its interface folders under AMENT_PREFIX_PATH.
_INTERFACE_SUFFIXES = ("_msgs", "_srvs", "_interfaces")
_INTERFACE_KINDS = ("msg", "srv", "action")


def _has_interfaces(name: str) -> bool:
    """Tell whether a prefix on AMENT_PREFIX_PATH holds interface folders of package `name`."""
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        share = os.path.join(prefix, "share", name)
        if prefix and any(os.path.isdir(os.path.join(share, k)) for k in _INTERFACE_KINDS):
            return True
    return False


def _may_answer(name: str) -> bool:
    """Tell whether the layer may answer top-level `name` (cheap: no ar4sim import)."""
    return name in _TOPS or name.endswith(_INTERFACE_SUFFIXES) or _has_interfaces(name)


class _Trigger:
    """Installs ar4sim's rclpy aliases at the first import they may answer, then steps aside."""

    def find_spec(
        self,
        fullname: str,
        path: Sequence[str] | None,
        target: ModuleType | None = None,
    ) -> importlib.machinery.ModuleSpec | None:
        """Install the aliases for a name they may answer and return its spec, else None."""
        if "." in fullname or not _may_answer(fullname):
            return None
        sys.meta_path.remove(self)
        try:
            from ar4sim.rclpy.aliases import install_aliases

            install_aliases()
        except Exception as exc:  # noqa: BLE001 - a broken layer must not break every import
            print(f"ar4sim: the rclpy layer could not be installed: {exc}", file=sys.stderr)
            return None
        for finder in list(sys.meta_path):
            find_spec = getattr(finder, "find_spec", None)
            spec = find_spec(fullname, path, target) if find_spec is not None else None
            if spec is not None:
                return spec
        return None


def _install_trigger() -> None:
    """Put the trigger after every finder (in front where AR4SIM_RCLPY=ar4sim forces)."""
    if os.environ.get("AR4SIM_RCLPY", "") == "ar4sim":
        sys.meta_path.insert(0, _Trigger())
    else:
        sys.meta_path.append(_Trigger())


def _run_next_sitecustomize() -> None:
    """Run the `sitecustomize` that the path holds after this folder, where there is one."""
    here = os.path.dirname(os.path.abspath(__file__))
    entries = [os.path.abspath(entry or os.curdir) for entry in sys.path]
    if here not in entries:
        return
    later = sys.path[entries.index(here) + 1 :]
    spec = importlib.machinery.PathFinder.find_spec("sitecustomize", later)
    if spec is None or spec.loader is None or spec.origin == os.path.abspath(__file__):
        return
    # What importlib.util.module_from_spec makes of a source file's spec, without its imports.
    module = type(sys)(spec.name)
    module.__spec__ = spec
    module.__loader__ = spec.loader
    module.__file__ = spec.origin
    module.__cached__ = spec.cached  # type: ignore[attr-defined]
    # From here on `import sitecustomize` is the system's own, as without this folder.
    sys.modules["sitecustomize"] = module
    spec.loader.exec_module(module)


_install_trigger()
_run_next_sitecustomize()
