"""What the ways into the rclpy layer cost at start-up.

- store_s / store_big_share_s: a new process building the default message store, with no
  AMENT_PREFIX_PATH and with one that holds a big share folder (SHARE_PACKAGES packages as a
  ROS 2 install has them: most without interfaces, 40 with copies of interface packages the
  store already has, which are skipped, and one user package `my_pkg` with a message), each the
  median of RUNS runs after one untimed run that writes the cache.
- python_s / python_boot_s: `python -c pass`, plain and with the `ar4sim env` boot folder on
  PYTHONPATH (the start-up every interpreter of such a shell pays).
Prints one JSON line; goal: the big share folder adds under 0.05 s to the store.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

RUNS = int(os.environ.get("BENCH_RUNS", "5"))
SHARE_PACKAGES = 600
GOAL_ADDED_S = 0.05
STORE = "from ar4sim.msgs.store import default_store; assert 'my_pkg/msg/Thing' in " \
        "default_store() or 'AMENT_PREFIX_PATH' not in __import__('os').environ"
BOOT = Path(__file__).resolve().parents[1] / "src" / "ar4sim" / "rclpy" / "boot"
KNOWN = ("std_msgs", "sensor_msgs", "geometry_msgs", "std_srvs", "builtin_interfaces")


def big_prefix(root: Path) -> Path:
    """Write a prefix whose share folder looks like a ROS 2 install's; return it."""
    share = root / "share"
    for index in range(SHARE_PACKAGES):
        package = share / f"package_{index:03d}"
        (package / "cmake").mkdir(parents=True)
        (package / "package.xml").write_text("<package/>\n")
    for index in range(40):
        name = KNOWN[index % len(KNOWN)] if index < len(KNOWN) else f"known_{index}"
        folder = share / name / "msg"
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "Copy.msg").write_text("int32 data\n")
    (share / "my_pkg" / "msg").mkdir(parents=True)
    (share / "my_pkg" / "msg" / "Thing.msg").write_text("string text\nint32 count\n")
    return root


def timed(argv: list[str], env: dict[str, str]) -> float:
    """Return the wall time of one run of `argv`, which must succeed."""
    start = time.perf_counter()
    subprocess.run(argv, env=env, check=True, capture_output=True)
    return time.perf_counter() - start


def median_of(argv: list[str], env: dict[str, str]) -> float:
    """Run once untimed (caches, bytecode), then RUNS times; return the median."""
    timed(argv, env)
    return statistics.median(timed(argv, env) for _ in range(RUNS))


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="ar4sim-bench-rclpy-") as scratch:
        base = {k: v for k, v in os.environ.items() if k not in ("AMENT_PREFIX_PATH", "PYTHONPATH")}
        base["AR4SIM_CACHE_DIR"] = str(Path(scratch) / "cache")
        store = [sys.executable, "-c", STORE]
        store_s = median_of(store, base)
        big = {**base, "AMENT_PREFIX_PATH": str(big_prefix(Path(scratch) / "install"))}
        big_s = median_of(store, big)
        plain = [sys.executable, "-c", "pass"]
        python_s = median_of(plain, base)
        boot_s = median_of(plain, {**base, "PYTHONPATH": str(BOOT)})
    print(json.dumps({
        "store_s": round(store_s, 4),
        "store_big_share_s": round(big_s, 4),
        "python_s": round(python_s, 4),
        "python_boot_s": round(boot_s, 4),
        "share_packages": SHARE_PACKAGES,
        "goal_added_s": GOAL_ADDED_S,
    }))


if __name__ == "__main__":
    main()
