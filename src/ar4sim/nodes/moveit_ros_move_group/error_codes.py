"""moveit_msgs/msg/MoveItErrorCodes values, as move_group answers them (spec §3.7)."""

from __future__ import annotations

import enum


class ErrorCode(enum.IntEnum):
    """The `val` of a MoveItErrorCodes message."""

    SUCCESS = 1
    UNDEFINED = 0
    FAILURE = 99999
    PLANNING_FAILED = -1
    INVALID_MOTION_PLAN = -2
    MOTION_PLAN_INVALIDATED_BY_ENVIRONMENT_CHANGE = -3
    CONTROL_FAILED = -4
    UNABLE_TO_AQUIRE_SENSOR_DATA = -5
    TIMED_OUT = -6
    PREEMPTED = -7
    START_STATE_IN_COLLISION = -10
    INVALID_GROUP_NAME = -15
    INVALID_GOAL_CONSTRAINTS = -16
    INVALID_ROBOT_STATE = -17
    INVALID_LINK_NAME = -18
    FRAME_TRANSFORM_FAILURE = -21
    START_STATE_INVALID = -26
    GOAL_STATE_INVALID = -27
    NO_IK_SOLUTION = -31


def error_code_msg(store: object, code: int) -> object:
    """Return a moveit_msgs/msg/MoveItErrorCodes with `val` = `code` (message, source empty)."""
    return store.new("moveit_msgs/msg/MoveItErrorCodes", val=int(code))  # type: ignore[attr-defined]
