"""A pytest plugin that runs ros2/launch's own tests against ar4sim (see launch_upstream.py).

Loaded with `-p launch_upstream_plugin`: it answers `import launch`, `launch_xml`, `launch_yaml`
(and `launch_ros`) with ar4sim's modules for the whole session, before any test module is
imported, and writes each test's outcome to the JSON file named by LAUNCH_UPSTREAM_RESULTS.
"""

from __future__ import annotations

import json
import os
from typing import Any

import osrf_pycommon.process_utils  # noqa: F401 - ROS 2's `launch` imports it; tests rely on that

from ar4sim.launch.compat_aliases import ros_launch_aliases

_ALIASES = ros_launch_aliases()
_ALIASES.__enter__()  # for the session: the tests import `launch` at module level

_OUTCOMES: dict[str, dict[str, str]] = {}


def pytest_runtest_logreport(report: Any) -> None:
    """Keep one outcome per test: an error in setup or teardown wins over the call's."""
    entry = _OUTCOMES.setdefault(report.nodeid, {"outcome": "passed", "why": ""})
    if report.when == "call":
        if report.failed:
            entry.update(outcome="failed", why=_why(report))
        elif report.skipped:
            entry.update(outcome="skipped", why=_why(report))
    elif report.failed:
        entry.update(outcome="error", why=_why(report))
    elif report.skipped and report.when == "setup":
        entry.update(outcome="skipped", why=_why(report))


def pytest_collectreport(report: Any) -> None:
    """Count a module that does not import as one error, under its own path."""
    if report.failed:
        _OUTCOMES[report.nodeid] = {"outcome": "error", "why": _why(report)}


def pytest_sessionfinish(session: Any, exitstatus: int) -> None:
    path = os.environ.get("LAUNCH_UPSTREAM_RESULTS")
    if path:
        with open(path, "w", encoding="utf-8") as out:
            json.dump(_OUTCOMES, out, indent=1, sort_keys=True)


def pytest_unconfigure(config: Any) -> None:
    _ALIASES.__exit__(None, None, None)


def _why(report: Any) -> str:
    """Return the last line of the report's error: what a reader needs to sort failures."""
    text = str(getattr(report, "longrepr", "") or "")
    if isinstance(report.longrepr, tuple):  # a skip: (file, line, reason)
        text = str(report.longrepr[2])
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("E ")]
    return (errors[-1] if errors else lines[-1] if lines else "")[:300]
