"""Launch descriptions, actions and substitutions with the ROS 2 launch API.

`import launch` in a ROS 2 launch file resolves here while ar4sim loads it (see compat_aliases).
The names below are imported on first use, so that `import ar4sim.launch` stays cheap.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "Action": "ar4sim.launch.action",
    "Condition": "ar4sim.launch.condition",
    "Event": "ar4sim.launch.event",
    "EventHandler": "ar4sim.launch.event_handler",
    "BaseEventHandler": "ar4sim.launch.event_handler",
    "InvalidLaunchFileError": "ar4sim.launch.errors",
    "LaunchContext": "ar4sim.launch.launch_context",
    "LaunchDescription": "ar4sim.launch.launch_description",
    "LaunchDescriptionEntity": "ar4sim.launch.launch_description_entity",
    "LaunchDescriptionSource": "ar4sim.launch.launch_description_sources.launch_description_source",
    "LaunchError": "ar4sim.launch.errors",
    "LaunchIntrospector": "ar4sim.launch.launch_introspector",
    "LaunchService": "ar4sim.launch.launch_service",
    "SomeEntitiesType": "ar4sim.launch.some_entities_type",
    "SomeEntitiesType_types_tuple": "ar4sim.launch.some_entities_type",
    "SomeSubstitutionsType": "ar4sim.launch.some_substitutions_type",
    "SomeSubstitutionsType_types_tuple": "ar4sim.launch.some_substitutions_type",
    "Substitution": "ar4sim.launch.substitution",
}

# Subpackages that `import launch` makes reachable as attributes (`launch.actions.X`), as ROS 2's
# package does by importing them; here they load on first use.
_SUBPACKAGES = frozenset(
    {
        "actions",
        "conditions",
        "descriptions",
        "event_handlers",
        "events",
        "frontend",
        "launch_description_sources",
        "logging",
        "substitutions",
        "utilities",
    }
)

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    if name in _SUBPACKAGES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module 'ar4sim.launch' has no attribute '{name}'")
