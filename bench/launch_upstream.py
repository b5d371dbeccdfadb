"""ros2/launch's own test suites, run against ar4sim: how much of ROS 2 launch behaves the same.

    python bench/launch_upstream.py CHECKOUT

CHECKOUT is a checkout of https://github.com/ros2/launch at its `jazzy` branch (nothing is
fetched at run time). The tests of its `launch`, `launch_xml` and `launch_yaml` packages run
as they are, in a pytest of their own, with `import launch` (and launch_xml, launch_yaml,
launch_ros) answered by ar4sim's modules (`launch_upstream_plugin.py`) and the suite's own
helper folder (`launch/test`, for `temporary_environment`) on the path. Left out, with the
reason: the linters' tests (copyright, flake8, mypy, pep257 over upstream's own sources, which
are not what runs here) and the doctests of upstream's modules. Upstream's `launch/conftest.py`
is not loaded (`--noconftest`): its one hook only keeps those doctests away from `.launch.py`
files, and it is written for a pytest older than 8, which refuses it.

Prints one JSON line: passed, failed, errors (a test whose setup failed, or a module that does
not import, counts one), score = passed / (passed + failed + errors), left_out (with why),
and not_passed: each test that did not pass, with the last line of its error. Goal: score >= 0.95.
Exits 2 when CHECKOUT is missing or not such a checkout.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

SUITES = ("launch/test", "launch_xml/test", "launch_yaml/test")
LINTERS = ("test_copyright.py", "test_flake8.py", "test_mypy.py", "test_pep257.py")
PER_TEST_TIMEOUT_S = 60
HERE = Path(__file__).resolve().parent


def usage(why: str) -> None:
    sys.stderr.write(f"launch_upstream: {why}\n"
                     "usage: python bench/launch_upstream.py CHECKOUT  (a checkout of "
                     "github.com/ros2/launch, branch jazzy, holding launch/test, "
                     "launch_xml/test and launch_yaml/test)\n")
    raise SystemExit(2)


def run_suite(checkout: Path, suite: str, ignores: list[str]) -> dict[str, dict[str, str]]:
    """Run one package's tests in a pytest of their own, as colcon does; return the outcomes."""
    with tempfile.TemporaryDirectory(prefix="launch-upstream-") as tmp:
        results = Path(tmp) / "results.json"
        ini = Path(tmp) / "pytest.ini"
        # Upstream's pytest.ini asks for doctests of its sources: a config of our own instead.
        ini.write_text(f"[pytest]\ntimeout = {PER_TEST_TIMEOUT_S}\n", encoding="utf-8")
        env = {
            **os.environ,
            "LAUNCH_UPSTREAM_RESULTS": str(results),
            "PYTHONPATH": os.pathsep.join(
                [str(HERE), str(checkout / "launch" / "test"),
                 *filter(None, [os.environ.get("PYTHONPATH")])]),
        }
        command = [sys.executable, "-m", "pytest", "-p", "launch_upstream_plugin", "-c", str(ini),
                   "--rootdir", str(checkout), "-q", "-p", "no:cacheprovider", "--noconftest",
                   "--continue-on-collection-errors", *ignores, str(checkout / suite)]
        run = subprocess.run(command, cwd=tmp, env=env, capture_output=True, text=True,
                             timeout=1800)
        if not results.exists():
            sys.stderr.write(run.stdout[-4000:] + run.stderr[-4000:])
            raise SystemExit(f"launch_upstream: pytest wrote no results for {suite}")
        found: dict[str, dict[str, str]] = json.loads(results.read_text(encoding="utf-8"))
    return {f"{suite}/{test}" if not test.startswith(suite) else test: entry
            for test, entry in found.items()}


def main() -> None:
    given = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("ROS2_LAUNCH_CHECKOUT", "")
    if not given:
        usage("no checkout given")
    checkout = Path(given).resolve()
    missing = [s for s in SUITES if not (checkout / s).is_dir()]
    if missing:
        usage(f"{checkout} has no {', '.join(missing)}")
    left_out = []
    ignores = []
    for suite in SUITES:
        for name in LINTERS:
            path = checkout / suite / name
            if path.exists():
                ignores += ["--ignore", str(path)]
                left_out.append({"test": f"{suite}/{name}",
                                 "why": "a linter over upstream's own sources"})
    left_out.append({"test": "launch/conftest.py",
                     "why": "keeps doctests off .launch.py files; pytest 8 refuses its hook"})
    left_out.append({"test": "--doctest-modules",
                     "why": "doctests of upstream's modules, which do not run here"})
    outcomes: dict[str, dict[str, str]] = {}
    for suite in SUITES:
        outcomes.update(run_suite(checkout, suite, ignores))
    counts = {kind: 0 for kind in ("passed", "failed", "error", "skipped")}
    for entry in outcomes.values():
        counts[entry["outcome"]] += 1
    ran = counts["passed"] + counts["failed"] + counts["error"]
    print(json.dumps({
        "passed": counts["passed"], "failed": counts["failed"], "errors": counts["error"],
        "skipped": counts["skipped"],
        "score": round(counts["passed"] / ran, 3) if ran else 0.0,
        "left_out": left_out,
        "not_passed": {test: f"{e['outcome']}: {e['why']}" for test, e in sorted(outcomes.items())
                       if e["outcome"] in ("failed", "error")},
    }))


if __name__ == "__main__":
    main()
