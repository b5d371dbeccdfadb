"""ros2/launch's own test suites, run against ar4sim: how much of ROS 2 launch behaves the same.

    python bench/launch_upstream.py CHECKOUT [--launch-ros LAUNCH_ROS_CHECKOUT]

CHECKOUT is a checkout of https://github.com/ros2/launch at its `jazzy` branch (nothing is
fetched at run time). The tests of its `launch`, `launch_xml` and `launch_yaml` packages run
as they are, in a pytest of their own, with `import launch` (and launch_xml, launch_yaml,
launch_ros) answered by ar4sim's modules (`launch_upstream_plugin.py`) and the suite's own
helper folder (`launch/test`, for `temporary_environment`) on the path. Left out, with the
reason: the linters' tests (copyright, flake8, mypy, pep257 over upstream's own sources, which
are not what runs here) and the doctests of upstream's modules. Upstream's `launch/conftest.py`
is not loaded (`--noconftest`): its one hook only keeps those doctests away from `.launch.py`
files, and it is written for a pytest older than 8, which refuses it.

With `--launch-ros`, a checkout of https://github.com/ros2/launch_ros at `jazzy`: its
`test_launch_ros` suite runs too, with `import rclpy` answered by ar4sim's rclpy layer (its boot
folder on the path, as `ar4sim env` sets it up), and its figures go under the key `launch_ros`.

Prints one JSON line: passed, failed, errors (a test whose setup failed, or a module that does
not import, counts one), score = passed / (passed + failed + errors), left_out (with why),
and not_passed: each test that did not pass, with the last line of its error. Goal: score >= 0.95.
Exits 2 when CHECKOUT is missing or not such a checkout.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

SUITES = ("launch/test", "launch_xml/test", "launch_yaml/test")
ROS_SUITES = ("test_launch_ros/test",)
LINTERS = ("test_copyright.py", "test_flake8.py", "test_mypy.py", "test_pep257.py")
PER_TEST_TIMEOUT_S = 60
HERE = Path(__file__).resolve().parent


def usage(why: str) -> None:
    sys.stderr.write(f"launch_upstream: {why}\n"
                     "usage: python bench/launch_upstream.py CHECKOUT [--launch-ros CHECKOUT]  "
                     "(checkouts of github.com/ros2/launch and ros2/launch_ros, branch jazzy)\n")
    raise SystemExit(2)


def run_suite(checkout: Path, suite: str, ignores: list[str],
              extra_path: list[str] | None = None) -> dict[str, dict[str, str]]:
    """Run one package's tests in a pytest of their own, as colcon does; return the outcomes."""
    with tempfile.TemporaryDirectory(prefix="launch-upstream-") as tmp:
        results = Path(tmp) / "results.json"
        ini = Path(tmp) / "pytest.ini"
        # Upstream's pytest.ini asks for doctests of its sources: a config of our own instead.
        ini.write_text(f"[pytest]\ntimeout = {PER_TEST_TIMEOUT_S}\n", encoding="utf-8")
        env = {
            **os.environ,
            "LAUNCH_UPSTREAM_RESULTS": str(results),
            # This folder's rclpy.py (a benchmark) would pass for a ROS 2 rclpy and keep the
            # layer, and with it `lifecycle_msgs`, `builtin_interfaces` …, out: force the layer.
            "AR4SIM_RCLPY": "ar4sim",
            "PYTHONPATH": os.pathsep.join(
                [str(HERE), str(checkout / "launch" / "test"), *(extra_path or []),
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


def figures(outcomes: dict[str, dict[str, str]]) -> dict[str, Any]:
    """Return the counts, the score and what did not pass, with why."""
    counts = {kind: 0 for kind in ("passed", "failed", "error", "skipped")}
    for entry in outcomes.values():
        counts[entry["outcome"]] += 1
    ran = counts["passed"] + counts["failed"] + counts["error"]
    return {
        "passed": counts["passed"], "failed": counts["failed"], "errors": counts["error"],
        "skipped": counts["skipped"],
        "score": round(counts["passed"] / ran, 3) if ran else 0.0,
        "not_passed": {test: f"{e['outcome']}: {e['why']}" for test, e in sorted(outcomes.items())
                       if e["outcome"] in ("failed", "error")},
    }


def linter_ignores(root: Path, suites: tuple[str, ...], left_out: list[dict[str, str]]
                   ) -> list[str]:
    """Return pytest's --ignore options for the linters' tests, noting each as left out."""
    ignores = []
    for suite in suites:
        for name in LINTERS:
            path = root / suite / name
            if path.exists():
                ignores += ["--ignore", str(path)]
                left_out.append({"test": f"{suite}/{name}",
                                 "why": "a linter over upstream's own sources"})
    return ignores


def checked(given: str, suites: tuple[str, ...]) -> Path:
    """Return the checkout at `given`, or stop with usage when it lacks one of `suites`."""
    if not given:
        usage("no checkout given")
    checkout = Path(given).resolve()
    missing = [s for s in suites if not (checkout / s).is_dir()]
    if missing:
        usage(f"{checkout} has no {', '.join(missing)}")
    return checkout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkout", nargs="?", default=os.environ.get("ROS2_LAUNCH_CHECKOUT", ""))
    parser.add_argument("--launch-ros", default="", help="a checkout of ros2/launch_ros, jazzy")
    args = parser.parse_args()
    checkout = checked(args.checkout, SUITES)
    launch_ros = checked(args.launch_ros, ROS_SUITES) if args.launch_ros else None
    left_out: list[dict[str, str]] = []
    ignores = linter_ignores(checkout, SUITES, left_out)
    left_out.append({"test": "launch/conftest.py",
                     "why": "keeps doctests off .launch.py files; pytest 8 refuses its hook"})
    left_out.append({"test": "--doctest-modules",
                     "why": "doctests of upstream's modules, which do not run here"})
    outcomes: dict[str, dict[str, str]] = {}
    for suite in SUITES:
        outcomes.update(run_suite(checkout, suite, ignores))
    out = {**figures(outcomes), "left_out": left_out}
    if launch_ros is not None:
        import ar4sim.rclpy

        boot = str(Path(ar4sim.rclpy.__file__).parent / "boot")
        ros_left_out: list[dict[str, str]] = []
        ros_ignores = linter_ignores(launch_ros, ROS_SUITES, ros_left_out)
        ros: dict[str, dict[str, str]] = {}
        for suite in ROS_SUITES:
            ros.update(run_suite(launch_ros, suite, ros_ignores, extra_path=[boot]))
        out["launch_ros"] = {**figures(ros), "left_out": ros_left_out}
    print(json.dumps(out))


if __name__ == "__main__":
    main()
