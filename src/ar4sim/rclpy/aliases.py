"""Make `import rclpy`, `import tf2_ros` and the interface packages resolve to ar4sim's layer.

A ROS 2 Python node imports `rclpy`, `rclpy.node`, `tf2_ros`, `std_msgs.msg` and so on. While
the aliases are active, `rclpy.X` is `ar4sim.rclpy.X`, `tf2_ros.X` is `ar4sim.rclpy.tf2_ros.X`,
and every package of the message store (`sensor_msgs.msg`, `std_srvs.srv`, …) is answered by
the interface finder of `ar4sim.rclpy.rosidl`.

The shadowing rule: a real ROS 2 rclpy wins. When one is importable (a spec for `rclpy` whose
origin is not inside the ar4sim package), installing puts nothing in place and says so on
stderr, unless forced (`force=True`, or `AR4SIM_RCLPY=ar4sim` in the environment). Without
force the interface finder goes after every other finder, so a real `sensor_msgs` on the path
wins too; forced, both finders go first.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any, TextIO

from ar4sim.import_aliases import AliasFinder, displace, install, prefix_rule, remove

if TYPE_CHECKING:
    from ar4sim.msgs.store import TypeStore

#: The environment variable that chooses whose rclpy answers `import rclpy`.
FORCE_ENV = "AR4SIM_RCLPY"
#: Its value that forces ar4sim's layer even where a real rclpy is importable.
FORCE_VALUE = "ar4sim"
#: Its value that leaves the choice to the shadowing rule (as when it is unset).
AUTO_VALUE = "auto"

_PREFIXES = {
    "rclpy": "ar4sim.rclpy",
    "tf2_ros": "ar4sim.rclpy.tf2_ros",
    # Answered only where ar4sim ships the module; the finder skips targets that do not exist.
    "tf2_geometry_msgs": "ar4sim.rclpy.tf2_geometry_msgs",
}

target_of = prefix_rule(_PREFIXES)
"""Return the ar4sim module that answers import `name`, or None where it is not aliased."""

#: The top-level names the aliases answer besides the interface packages.
ALIASED_TOPS: tuple[str, ...] = tuple(_PREFIXES)

_AR4SIM_DIR = Path(__file__).resolve().parent.parent


class RclpyAliasFinder(AliasFinder):
    """The finder of `rclpy`, `tf2_ros` (its own class: nested installs look for it)."""

    def __init__(self) -> None:
        super().__init__(target_of)


@dataclass
class RclpyAliases:
    """What one `install_aliases` did, for `remove_aliases` to undo."""

    active: bool
    """Whether ar4sim's layer answers `import rclpy` now (through this install or an outer one)."""
    shadowed_by: str | None = None
    """Where the real rclpy that kept the aliases out lives (None: nothing kept them out)."""
    forced: bool = False
    finder: RclpyAliasFinder | None = None
    """The finder this install put in place (None: nothing, or an outer install's is in use)."""
    interface_finder: Any = None
    displaced: dict[str, ModuleType] = field(default_factory=dict)


def forced_by_environment(environ: Mapping[str, str] | None = None) -> bool:
    """Return whether `AR4SIM_RCLPY` forces ar4sim's layer; raise ValueError for a bad value."""
    value = (os.environ if environ is None else environ).get(FORCE_ENV, "")
    if value in ("", AUTO_VALUE):
        return False
    if value == FORCE_VALUE:
        return True
    raise ValueError(
        f"{FORCE_ENV}={value!r} is not understood; use {FORCE_ENV}={FORCE_VALUE} to use ar4sim's "
        f"rclpy layer even where a ROS 2 rclpy is installed, or {FORCE_ENV}={AUTO_VALUE} (or "
        "leave it unset) to let an installed ROS 2 rclpy win"
    )


def _is_ours(origin: str) -> bool:
    """Tell whether a module file lies inside the ar4sim package."""
    try:
        return Path(origin).resolve().is_relative_to(_AR4SIM_DIR)
    except (OSError, ValueError):
        return False


def real_rclpy_origin() -> str | None:
    """Return the file of a ROS 2 rclpy that `import rclpy` would find without ar4sim, else None.

    Asked of every finder but ar4sim's own, as the import system would ask them; a namespace
    package (a bare `rclpy/` folder without `__init__.py`) is not an rclpy.
    """
    loaded = sys.modules.get("rclpy")
    if loaded is not None:
        origin = getattr(loaded, "__file__", None)
        return origin if origin and not _is_ours(origin) else None
    for finder in sys.meta_path:
        if isinstance(finder, AliasFinder) or _is_interface_finder(finder):
            continue
        find_spec = getattr(finder, "find_spec", None)
        if find_spec is None:
            continue
        try:
            spec = find_spec("rclpy", None)
        except (ImportError, ValueError):
            continue
        if spec is None:
            continue
        origin = spec.origin
        if not origin or origin == "namespace" or not spec.has_location:
            return None
        return None if _is_ours(origin) else origin
    return None


def _is_interface_finder(finder: object) -> bool:
    """Tell whether `finder` is the interface finder of ar4sim.rclpy.rosidl."""
    return type(finder).__module__.startswith("ar4sim.")


def shadow_notice(origin: str) -> str:
    """Return the one line that says a real rclpy keeps ar4sim's layer out, and how to force it."""
    return (
        f"ar4sim: a ROS 2 rclpy is installed ({origin}); it answers 'import rclpy' and ar4sim's "
        f"rclpy layer stays out of the way (set {FORCE_ENV}={FORCE_VALUE} to use ar4sim's layer "
        "anyway)"
    )


def install_aliases(
    *,
    force: bool | None = None,
    store: TypeStore | None = None,
    stream: TextIO | None = None,
) -> RclpyAliases:
    """Make `rclpy`, `tf2_ros` and the interface packages resolve to ar4sim; return the record.

    `force=None` reads `AR4SIM_RCLPY`. Where a real rclpy is importable and nothing forces, this
    installs nothing and writes `shadow_notice` to `stream` (default: stderr). Installs nest:
    while one is active, another does nothing and `remove_aliases` of it leaves the outer one.
    """
    if any(isinstance(finder, RclpyAliasFinder) for finder in sys.meta_path):
        return RclpyAliases(active=True)
    forced = forced_by_environment() if force is None else force
    origin = real_rclpy_origin()
    if origin is not None and not forced:
        print(shadow_notice(origin), file=sys.stderr if stream is None else stream)
        return RclpyAliases(active=False, shadowed_by=origin)
    from ar4sim.rclpy.rosidl import install_interface_finder

    finder = RclpyAliasFinder()
    displaced = displace(target_of)
    interface_finder = install_interface_finder(store)
    if not forced:
        # After the path finders: an interface package installed for real is found first.
        sys.meta_path.remove(interface_finder)
        sys.meta_path.append(interface_finder)
    install(finder)
    return RclpyAliases(
        active=True,
        shadowed_by=origin,
        forced=forced,
        finder=finder,
        interface_finder=interface_finder,
        displaced=displaced,
    )


def remove_aliases(aliases: RclpyAliases) -> None:
    """Undo `install_aliases`: its finders, the aliases they created, the modules set aside."""
    if aliases.interface_finder is not None:
        from ar4sim.rclpy.rosidl import remove_interface_finder

        remove_interface_finder(aliases.interface_finder)
        aliases.interface_finder = None
    if aliases.finder is not None:
        remove(aliases.finder, aliases.displaced)
        aliases.finder = None
        aliases.displaced = {}


@contextmanager
def rclpy_aliases(
    *, force: bool | None = None, store: TypeStore | None = None
) -> Iterator[RclpyAliases]:
    """Keep the aliases active inside the block (see `install_aliases`); yield the record."""
    aliases = install_aliases(force=force, store=store)
    try:
        yield aliases
    finally:
        remove_aliases(aliases)

