"""The boolean substitutions under the one module name ROS 2 gives them.

Each lives in a module of its own; a launch file that imports them from
`launch.substitutions.boolean_substitution` finds them here.
"""

from ar4sim.launch.substitutions.all_substitution import AllSubstitution
from ar4sim.launch.substitutions.and_substitution import AndSubstitution
from ar4sim.launch.substitutions.any_substitution import AnySubstitution
from ar4sim.launch.substitutions.not_substitution import NotSubstitution
from ar4sim.launch.substitutions.or_substitution import OrSubstitution

__all__ = [
    "AllSubstitution",
    "AndSubstitution",
    "AnySubstitution",
    "NotSubstitution",
    "OrSubstitution",
]
