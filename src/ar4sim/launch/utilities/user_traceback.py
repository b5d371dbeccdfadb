"""Show where a launch file's own code failed, without the frames of ar4sim itself."""

from __future__ import annotations

import os
import traceback
from pathlib import Path


def format_user_traceback(exc: BaseException) -> str:
    """Return the traceback of `exc` (or of its cause) keeping only launch-file frames.

    Frames in ar4sim's own code are left out, except those of the launch files it ships
    (its `share/` folder), which are launch files like any other.
    """
    own = str(Path(__file__).resolve().parents[2])
    share = os.path.join(own, "share")
    cause = exc.__cause__ or exc
    frames = [
        frame
        for frame in traceback.extract_tb(cause.__traceback__)
        if not frame.filename.startswith(own) or frame.filename.startswith(share)
    ]
    lines = ["Traceback (most recent call last), in the launch file:\n"]
    lines += traceback.format_list(frames)
    lines += traceback.format_exception_only(type(cause), cause)
    return "".join(lines).rstrip()
