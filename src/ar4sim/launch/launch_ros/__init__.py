"""The launch_ros API: Node, namespaces, remaps, parameters, package look-ups, composition.

The subpackages are imported here, as launch_ros does, so that `import launch_ros` alone gives
`launch_ros.actions.Node` and registers the markup tags of every action and substitution.
"""

from ar4sim.launch.launch_ros import (
    actions,
    descriptions,
    event_handlers,
    events,
    ros_adapters,
    substitutions,
    utilities,
)

__all__ = [
    "actions",
    "descriptions",
    "event_handlers",
    "events",
    "ros_adapters",
    "substitutions",
    "utilities",
]
