"""Where rosidl puts a type: its Python module (``sensor_msgs.msg._joint_state``) and names."""

from __future__ import annotations

import re

from ar4sim.msgs.names import split_name
from ar4sim.msgs.store import TypeStore

# An upper-case letter starts a word after a lower-case letter or digit, and where it starts
# a capitalised word after other capitals (``TFMessage`` is ``tf_message``, ``UInt8`` is
# ``u_int8``).
_WORD_START = re.compile(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])")


def snake_case(name: str) -> str:
    """Return a CamelCase type name in lower case with underscores, as rosidl names modules."""
    return _WORD_START.sub("_", name).lower()


def interface_of(store: TypeStore, name: str) -> str:
    """Return the interface a type is part of: itself, or the service or action it comes from.

    ``std_srvs/srv/SetBool_Request`` is part of ``std_srvs/srv/SetBool``;
    ``control_msgs/action/FollowJointTrajectory_SendGoal_Request`` of the action.
    """
    package, folder, base = split_name(name)
    words = base.split("_")
    # The longest prefix that is an interface of the folder's kind: an action's SendGoal part
    # is itself a service, but lives in the action's module.
    for end in range(len(words), 0, -1):
        candidate = f"{package}/{folder}/{'_'.join(words[:end])}"
        if candidate in store and store.kind(candidate) == folder:
            return candidate
    return name


def module_name(store: TypeStore, name: str) -> str:
    """Return the rosidl module of a type: ``sensor_msgs.msg._joint_state``."""
    package, folder, base = split_name(interface_of(store, name))
    return f"{package}.{folder}._{snake_case(base)}"
