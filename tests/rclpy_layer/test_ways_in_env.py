"""`ar4sim env`: after `eval "$(ar4sim env)"`, plain `python` imports ar4sim's rclpy layer."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ar4sim.cli.env import BOOT_DIR, env_lines
from ar4sim.rclpy.aliases import ALIASED_TOPS, FORCE_ENV

BASH = shutil.which("bash")
needs_bash = pytest.mark.skipif(BASH is None, reason="bash is not installed")
# A PATH on which `python` is not ar4sim's: only the system's folders.
SYSTEM_PATH = os.pathsep.join(p for p in ("/usr/local/bin", "/usr/bin", "/bin") if os.path.isdir(p))


def shell(script: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    """Run `script` in bash with a plain PATH, no PYTHONPATH and no force of the user's."""
    assert BASH is not None
    environ = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", FORCE_ENV)}
    environ["PATH"] = SYSTEM_PATH
    environ["AR4SIM"] = f"{sys.executable} -m ar4sim"
    environ.update(env or {})
    return subprocess.run(
        [BASH, "-c", script], capture_output=True, text=True, env=environ, timeout=60, check=False
    )


@needs_bash
def test_eval_makes_plain_python_use_the_layer(tmp_path: Path) -> None:
    script = tmp_path / "my_node.py"
    script.write_text("import sys, rclpy\nprint(sys.executable, rclpy.__name__)\n")
    done = shell(f'eval "$($AR4SIM env)" && python {script}')
    assert done.returncode == 0, done.stderr
    executable, name = done.stdout.split()
    assert Path(executable).parent == Path(sys.executable).parent
    assert name == "ar4sim.rclpy"


@needs_bash
def test_start_up_imports_nothing_of_ar4sim_until_rclpy_is_imported() -> None:
    probe = (
        "import sys; before = 'ar4sim' in sys.modules; import std_msgs.msg; "
        "print(before, 'ar4sim.rclpy.aliases' in sys.modules)"
    )
    done = shell(f'eval "$($AR4SIM env)" && python -c "{probe}"')
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False", "True"]


@needs_bash
def test_a_later_sitecustomize_still_runs(tmp_path: Path) -> None:
    own = tmp_path / "site"
    own.mkdir()
    (own / "sitecustomize.py").write_text("import os\nos.environ['SEEN_OWN_SITE'] = 'yes'\n")
    probe = "import os, rclpy; print(os.environ.get('SEEN_OWN_SITE'), rclpy.__name__)"
    done = shell(f'eval "$($AR4SIM env)" && python -c "{probe}"', env={"PYTHONPATH": str(own)})
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["yes", "ar4sim.rclpy"]


@needs_bash
def test_a_real_rclpy_is_left_alone_and_the_user_told(tmp_path: Path) -> None:
    ros = tmp_path / "ros"
    (ros / "rclpy").mkdir(parents=True)
    (ros / "rclpy" / "__init__.py").write_text("WHO = 'real'\n")
    done = shell("$AR4SIM env", env={"PYTHONPATH": str(ros)})
    assert done.returncode == 0, done.stderr
    assert done.stdout and all(line.startswith("#") for line in done.stdout.splitlines())
    assert str(ros / "rclpy" / "__init__.py") in done.stderr and "--force" in done.stderr
    forced = shell("$AR4SIM env --force", env={"PYTHONPATH": str(ros)})
    assert f"export {FORCE_ENV}=ar4sim" in forced.stdout.splitlines()
    probe = "import rclpy; print(getattr(rclpy, 'WHO', rclpy.__name__))"
    forced_run = f'eval "$($AR4SIM env --force)" && python -c "{probe}"'
    done = shell(forced_run, env={"PYTHONPATH": str(ros)})
    assert done.stdout.strip() == "ar4sim.rclpy", done.stderr


def test_fish_lines_and_quoting() -> None:
    lines = env_lines(
        shell="fish",
        bin_dir=Path("/opt/my env/bin"),
        boot_dir=Path("/opt/boot"),
        shadowed_by=None,
        force=False,
    )
    assert lines[-2:] == [
        "set -gx PATH '/opt/my env/bin' $PATH",
        "set -gx PYTHONPATH /opt/boot $PYTHONPATH",
    ]
    sh = env_lines(
        shell="sh", bin_dir=Path("/b"), boot_dir=Path("/boot"), shadowed_by=None, force=True
    )
    assert sh[-3:] == [
        'export PATH=/b"${PATH:+:$PATH}"',
        'export PYTHONPATH=/boot"${PYTHONPATH:+:$PYTHONPATH}"',
        f"export {FORCE_ENV}=ar4sim",
    ]


def test_the_boot_trigger_knows_the_names_the_aliases_answer() -> None:
    probe = (
        "import sys; (t,) = [f for f in sys.meta_path if type(f).__name__ == '_Trigger']; "
        "print(','.join(type(t).find_spec.__globals__['_TOPS']))"
    )
    environ = {k: v for k, v in os.environ.items() if k != FORCE_ENV}
    environ["PYTHONPATH"] = str(BOOT_DIR)
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, env=environ, check=False
    )
    assert done.stdout.strip().split(",") == list(ALIASED_TOPS), done.stderr
