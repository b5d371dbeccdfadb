"""docs/examples/launch_features: Jazzy's newer launch features, in Python, XML and YAML forms,
run with `ar4sim launch` as a user runs them."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parents[2] / "docs" / "examples" / "launch_features"


def launch(name: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ar4sim", "launch", str(EXAMPLE / name), *args],
                          capture_output=True, text=True, timeout=60, check=False)


@pytest.mark.parametrize("form", ["py", "xml", "yaml"])
def test_each_form_says_the_same_for_each_arm(form: str) -> None:
    for arm, side, right_only in (("left", "the left arm", False),
                                  ("right", "not the left arm", True)):
        done = launch(f"features.launch.{form}", f"arm:={arm}")
        out = done.stdout + done.stderr
        assert done.returncode == 0, out
        assert "greeting: hello from a file beside the launch file" in out
        assert f"side: {side}\n" in out
        assert ("]: to the right arm only" in out) is right_only
        assert "worker ran" in out


def test_python_form_answers_completion_and_drops_the_unregistered_handler() -> None:
    done = launch("features.launch.py")
    out = done.stdout + done.stderr
    assert done.returncode == 0, out
    assert out.index("greeting: hello") < out.index("the greeting has run")
    assert out.index("worker ran") > 0 and "never shown" not in out


def test_a_value_outside_the_choices_is_refused_before_anything_starts() -> None:
    done = launch("features.launch.xml", "arm:=middle")
    assert done.returncode == 1
    assert "middle" in done.stderr and "left" in done.stderr and "worker ran" not in done.stdout
