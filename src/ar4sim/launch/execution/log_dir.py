"""The folder a run logs to: `$AR4SIM_LOG_DIR` or `~/.ar4sim/log`, one sub-folder per run."""

from __future__ import annotations

import datetime
import os
import socket
from collections.abc import Mapping
from pathlib import Path


def log_base(environ: Mapping[str, str] | None = None) -> Path:
    """Return the folder that holds the runs' folders."""
    env = os.environ if environ is None else environ
    if env.get("AR4SIM_LOG_DIR"):
        return Path(env["AR4SIM_LOG_DIR"])
    return Path.home() / ".ar4sim" / "log"


def create_run_log_dir(environ: Mapping[str, str] | None = None) -> Path:
    """Create and return `<base>/<date-time>-<host>-<pid>/`, as ros2 launch names its folders."""
    stamp = datetime.datetime.now().strftime("%Y-%m-%d-%H-%M-%S-%f")
    folder = log_base(environ) / f"{stamp}-{socket.gethostname()}-{os.getpid()}"
    folder.mkdir(parents=True, exist_ok=True)
    return folder
