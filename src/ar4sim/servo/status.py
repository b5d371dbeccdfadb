"""Servo's status codes (moveit_msgs/ServoStatus) and the fixed text published with each."""

from __future__ import annotations

import enum


class ServoStatus(enum.IntEnum):
    """The outcome of one servo cycle, as moveit_servo's StatusCode numbers them."""

    INVALID = -1
    NO_WARNING = 0
    DECELERATE_FOR_APPROACHING_SINGULARITY = 1
    HALT_FOR_SINGULARITY = 2
    DECELERATE_FOR_LEAVING_SINGULARITY = 3
    DECELERATE_FOR_COLLISION = 4
    HALT_FOR_COLLISION = 5
    JOINT_BOUND = 6

    @property
    def message(self) -> str:
        """Return the human-readable description published in ServoStatus.message."""
        return _MESSAGES[self]


_MESSAGES = {
    ServoStatus.INVALID: "Invalid",
    ServoStatus.NO_WARNING: "No warnings",
    ServoStatus.DECELERATE_FOR_APPROACHING_SINGULARITY:
        "Moving closer to a singularity, decelerating",
    ServoStatus.HALT_FOR_SINGULARITY: "Very close to a singularity, emergency stop",
    ServoStatus.DECELERATE_FOR_LEAVING_SINGULARITY: "Moving away from a singularity, decelerating",
    ServoStatus.DECELERATE_FOR_COLLISION: "Close to a collision, decelerating",
    ServoStatus.HALT_FOR_COLLISION: "Collision detected, emergency stop",
    ServoStatus.JOINT_BOUND: "Close to a joint bound (position or speed), slowing",
}
