"""Make `import launch`, `launch_ros` and friends resolve to ar4sim.launch while a launch runs.

A ROS 2 launch file imports `launch.actions`, `launch_ros.actions` and so on. While ar4sim loads
and runs such a file, a meta-path finder at the front of `sys.meta_path` answers those names
with the ar4sim modules of the same role (`launch.X` is `ar4sim.launch.X`, `launch_ros.X` is
`ar4sim.launch.launch_ros.X`), and behind it the rclpy layer's aliases answer the interface
packages a launch file imports for their constants (`lifecycle_msgs.msg.Transition`) and
`rclpy` (where no ROS 2 rclpy is installed, as `ar4sim.rclpy.aliases` rules). Nothing else is
shadowed, and when the outermost `with` ends the finder and every alias it put into
`sys.modules` are removed again. `ament_index_python` needs
no alias: ar4sim ships a real package of that name that answers from its own package index.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager

from ar4sim.import_aliases import AliasFinder, displace, install, prefix_rule, remove

_PREFIXES = {
    "launch": "ar4sim.launch",
    "launch_ros": "ar4sim.launch.launch_ros",
}
_SOURCES = "ar4sim.launch.launch_description_sources"
# `launch_xml` and `launch_yaml` are packages of their own upstream, with the modules below.
_EXACT = {
    f"launch_{kind}{module}": target
    for kind in ("xml", "yaml")
    for module, target in (
        ("", f"ar4sim.launch.frontend.launch_{kind}"),
        (".entity", f"ar4sim.launch.frontend.launch_{kind}"),
        (".parser", f"ar4sim.launch.frontend.launch_{kind}"),
        (".launch_description_sources", _SOURCES),
        (
            f".launch_description_sources.{kind}_launch_description_source",
            f"{_SOURCES}.{kind}_launch_description_source",
        ),
    )
}

_rule = prefix_rule(_PREFIXES, _EXACT)


def target_of(name: str) -> str | None:
    """Return the ar4sim module that answers import `name`, or None if it is not aliased."""
    return _rule(name)


class _LaunchAliasFinder(AliasFinder):
    """The finder of the launch names (its own class: nested blocks look for it)."""

    def __init__(self) -> None:
        super().__init__(target_of)


@contextmanager
def ros_launch_aliases() -> Iterator[None]:
    """Answer `launch`, `launch_ros` (and launch_xml, launch_yaml) with ar4sim inside the block.

    Blocks nest: only the outermost one installs and removes the finder. The finder itself, in
    `sys.meta_path`, is the only record of that, so this module keeps no state of its own.
    """
    if any(isinstance(finder, _LaunchAliasFinder) for finder in sys.meta_path):
        yield
        return
    import io

    from ar4sim.rclpy.aliases import install_aliases, remove_aliases

    finder = _LaunchAliasFinder()
    displaced = displace(target_of)
    install(finder)
    # Quietly: where a ROS 2 rclpy is installed it answers, and its packages with it.
    interfaces = install_aliases(stream=io.StringIO())
    try:
        yield
    finally:
        remove_aliases(interfaces)
        remove(finder, displaced)
