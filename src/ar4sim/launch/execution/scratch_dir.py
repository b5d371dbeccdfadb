"""A launch's scratch folder: the temporary files made while it runs go when it ends.

ROS 2 launch files make temporary files freely: every parameters dict of a node becomes a YAML
file, and the upstream dual-arm example writes its controllers file with `tempfile` and never
deletes it. While a launch runs, Python's `tempfile` hands out names inside one folder of this
run's, `<tmp>/ar4sim-launch-<pid>-…`, removed when the launch ends (Ctrl-C included). A launch
that was killed cannot clean up; the next launch removes the folders whose process is gone.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

PREFIX = "ar4sim-launch-"


class ScratchDir:
    """One run's temporary folder, made `tempfile`'s default until `close()`."""

    def __init__(self, base: Path | None = None) -> None:
        self.base = Path(base) if base is not None else Path(tempfile.gettempdir())
        remove_orphans(self.base)
        self.path = Path(tempfile.mkdtemp(prefix=f"{PREFIX}{os.getpid()}-", dir=self.base))
        self._previous = tempfile.tempdir
        # tempfile is process-wide state; the launch owns the process while it runs, and a
        # launch file's own `tempfile.NamedTemporaryFile(delete=False)` can be reached no other way.
        tempfile.tempdir = str(self.path)

    def close(self) -> None:
        """Give `tempfile` back its previous folder and remove this run's folder and all in it."""
        if tempfile.tempdir == str(self.path):
            previous = self._previous
            # Runs that overlap in one process may end out of order: a folder an earlier run
            # has removed meanwhile is no default to go back to.
            tempfile.tempdir = previous if previous is None or os.path.isdir(previous) else None
        shutil.rmtree(self.path, ignore_errors=True)


def remove_orphans(base: Path) -> list[Path]:
    """Remove the scratch folders in `base` whose launch process no longer runs; return them."""
    removed: list[Path] = []
    try:
        entries = list(base.iterdir())
    except OSError:
        return removed
    for entry in entries:
        pid = _owner_pid(entry.name)
        if pid is None or _alive(pid) or not entry.is_dir():
            continue
        try:
            if entry.stat().st_uid != os.getuid():
                continue
        except OSError:
            continue
        shutil.rmtree(entry, ignore_errors=True)
        removed.append(entry)
    return removed


def _owner_pid(name: str) -> int | None:
    if not name.startswith(PREFIX):
        return None
    digits = name[len(PREFIX):].split("-", 1)[0]
    return int(digits) if digits.isdigit() else None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # someone else's process
    return True
