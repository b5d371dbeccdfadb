"""moveit_msgs/msg/MoveItErrorCodes values, as move_group answers them (spec §3.7)."""

from __future__ import annotations

from ar4sim.planning.error_codes import MoveItErrorCodes

# The planning package's table, under the name this node's modules use.
ErrorCode = MoveItErrorCodes


def error_code_msg(store: object, code: int) -> object:
    """Return a moveit_msgs/msg/MoveItErrorCodes with `val` = `code` (message, source empty)."""
    return store.new("moveit_msgs/msg/MoveItErrorCodes", val=int(code))  # type: ignore[attr-defined]
