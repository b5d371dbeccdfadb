"""The viewer's checks in a real browser, outside `make test`'s ten minutes.

They drive the page in headless chromium (software WebGL): both arms drawn apart, a joint slider
turning an arm, the teleop buttons and keys holding a jog, the planning panel's ghost and Plan &
Execute, and `make run`'s system end to end. Together they take about two minutes on two cores,
so the suite leaves them out (`-m 'not browser'` in pyproject) and this runs them: the tests
marked `browser`, in one pytest, printing one JSON line: passed, failed, errors, seconds, and the
failures' names. Exit status 0 only when every one passed.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def main() -> int:
    started = time.monotonic()
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-m", "browser",
         "tests/viewer"],
        cwd=REPO, capture_output=True, text=True,
    )
    seconds = time.monotonic() - started
    tail = run.stdout.strip().splitlines()[-1] if run.stdout.strip() else ""
    counts = {kind: int(n) for n, kind in re.findall(r"(\d+) (passed|failed|error)", tail)}
    failures = re.findall(r"^(?:FAILED|ERROR) (\S+)", run.stdout, re.MULTILINE)
    print(json.dumps({
        "bench": "browser",
        "passed": counts.get("passed", 0),
        "failed": counts.get("failed", 0),
        "errors": counts.get("error", 0),
        "seconds": round(seconds, 1),
        "failures": failures,
    }))
    if run.returncode != 0:
        sys.stderr.write(run.stdout[-6000:] + run.stderr[-2000:])
    return run.returncode


if __name__ == "__main__":
    sys.exit(main())
