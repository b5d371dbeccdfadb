"""Results of the hot-loop calls (`ReturnType`) and of lifecycle hooks (`CallbackReturn`)."""

from __future__ import annotations

from enum import Enum


class ReturnType(Enum):
    """What `read`, `update` and `write` return: the hot loop reports, it never raises."""

    OK = 0
    ERROR = 1


class CallbackReturn(Enum):
    """What a lifecycle hook (`on_init`, `on_configure`, `on_activate` …) returns."""

    SUCCESS = 0
    FAILURE = 1
    ERROR = 2
