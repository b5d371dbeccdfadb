"""The ways into the rclpy layer: the aliases and their shadowing rule, `ar4sim python`."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from ar4sim.rclpy.aliases import (
    FORCE_ENV,
    RclpyAliases,
    forced_by_environment,
    target_of,
)


def clean_env(env: dict[str, str] | None = None) -> dict[str, str]:
    """Return this environment without a force of the user's, updated with `env`."""
    environ = {k: v for k, v in os.environ.items() if k not in (FORCE_ENV, "PYTHONPATH")}
    environ.update(env or {})
    return environ


def python(
    code: str, *, path: tuple[Path, ...] = (), env: dict[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    """Run `code` in a fresh interpreter with `path` first on PYTHONPATH."""
    environ = clean_env(env)
    environ["PYTHONPATH"] = os.pathsep.join(str(p) for p in path)
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        env=environ,
        timeout=60,
        check=False,
    )


@pytest.fixture
def real_rclpy(tmp_path: Path) -> Path:
    """Return a folder holding a stand-in for a ROS 2 install: `rclpy` and `std_msgs`."""
    folder = tmp_path / "ros"
    (folder / "rclpy").mkdir(parents=True)
    (folder / "rclpy" / "__init__.py").write_text("WHO = 'real'\n")
    (folder / "std_msgs").mkdir()
    (folder / "std_msgs" / "__init__.py").write_text("WHO = 'real'\n")
    return folder


def test_names_map_to_the_layer() -> None:
    assert target_of("rclpy") == "ar4sim.rclpy"
    assert target_of("rclpy.node") == "ar4sim.rclpy.node"
    assert target_of("tf2_ros.buffer") == "ar4sim.rclpy.tf2_ros.buffer"
    assert target_of("rclpyx") is None and target_of("launch") is None


def test_force_comes_from_the_environment() -> None:
    assert forced_by_environment({}) is False
    assert forced_by_environment({FORCE_ENV: "auto"}) is False
    assert forced_by_environment({FORCE_ENV: "ar4sim"}) is True
    with pytest.raises(ValueError, match=r"AR4SIM_RCLPY='ros' is not understood.*=ar4sim"):
        forced_by_environment({FORCE_ENV: "ros"})


def test_aliases_exist_only_inside_the_block() -> None:
    # In a fresh interpreter: this test package's own folder is named rclpy.
    code = """
        import sys
        import ar4sim.rclpy, ar4sim.rclpy.node
        from ar4sim.rclpy.aliases import rclpy_aliases, real_rclpy_origin
        from ar4sim.rclpy.rosidl import interface_class

        def ours(name):
            module = sys.modules.get(name)
            return module is not None and module.__name__.startswith("ar4sim.")

        assert real_rclpy_origin() is None
        finders = list(sys.meta_path)
        with rclpy_aliases() as aliases:
            assert aliases.active and aliases.shadowed_by is None
            import rclpy, rclpy.node
            from std_msgs.msg import String
            assert rclpy is ar4sim.rclpy and rclpy.node is ar4sim.rclpy.node
            assert String is interface_class("std_msgs/msg/String")
            with rclpy_aliases() as inner:  # nested blocks share the outer one
                assert inner.active and inner.finder is None
                import rclpy.qos
            assert ours("rclpy.qos")
        assert not ours("rclpy") and not ours("rclpy.node") and not ours("std_msgs")
        assert sys.meta_path == finders
        assert ar4sim.rclpy.__spec__.name == "ar4sim.rclpy"
        try:
            import std_msgs.msg
        except ImportError:
            print("gone")
    """
    done = python(code)
    assert (done.returncode, done.stdout.strip()) == (0, "gone"), done.stderr


def test_a_real_rclpy_wins_and_the_notice_says_how_to_force(real_rclpy: Path) -> None:
    code = """
        from ar4sim.rclpy.aliases import install_aliases
        aliases = install_aliases()
        import rclpy
        print(rclpy.WHO, aliases.active)
    """
    done = python(code, path=(real_rclpy,))
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["real", "False"]
    (notice,) = done.stderr.splitlines()
    assert str(real_rclpy / "rclpy" / "__init__.py") in notice
    assert "AR4SIM_RCLPY=ar4sim" in notice


def test_forced_the_layer_answers_rclpy_and_interface_packages(real_rclpy: Path) -> None:
    code = """
        from ar4sim.rclpy.aliases import install_aliases
        aliases = install_aliases()
        import rclpy, std_msgs.msg
        print(rclpy.__name__, std_msgs.__name__, aliases.forced)
    """
    done = python(code, path=(real_rclpy,), env={FORCE_ENV: "ar4sim"})
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["ar4sim.rclpy", "std_msgs", "True"]
    assert done.stderr == ""
    probe = """
        from ar4sim.rclpy.rosidl import interface_class
        print(std_msgs.msg.String is interface_class("std_msgs/msg/String"))
    """
    done = python(code + probe, path=(real_rclpy,), env={FORCE_ENV: "ar4sim"})
    assert done.stdout.split()[-1] == "True", done.stderr


def test_a_real_interface_package_wins_unless_forced(tmp_path: Path) -> None:
    folder = tmp_path / "ros"
    (folder / "std_msgs").mkdir(parents=True)
    (folder / "std_msgs" / "__init__.py").write_text("WHO = 'real'\n")
    code = """
        from ar4sim.rclpy.aliases import install_aliases
        install_aliases()
        import rclpy, std_msgs, sensor_msgs.msg
        print(rclpy.__name__, getattr(std_msgs, 'WHO', 'ours'), sensor_msgs.msg.JointState.__name__)
    """
    done = python(code, path=(folder,))
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["ar4sim.rclpy", "real", "JointState"]
    done = python(code, path=(folder,), env={FORCE_ENV: "ar4sim"})
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["ar4sim.rclpy", "ours", "JointState"]


def test_an_empty_rclpy_folder_is_no_real_rclpy(tmp_path: Path) -> None:
    (tmp_path / "rclpy").mkdir()
    code = "from ar4sim.rclpy.aliases import real_rclpy_origin; print(real_rclpy_origin())"
    done = python(code, path=(tmp_path,))
    assert done.stdout.strip() == "None", done.stderr


# -- ar4sim python ---------------------------------------------------------------------------


def ar4sim(
    *words: str, cwd: Path | None = None, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    """Run the ar4sim command; return the finished process."""
    return subprocess.run(
        [sys.executable, "-m", "ar4sim", *words],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=clean_env(env),
        timeout=60,
        check=False,
    )


def test_python_runs_a_script_as_python_does(tmp_path: Path) -> None:
    (tmp_path / "sibling.py").write_text("NAME = 'sibling'\n")
    script = tmp_path / "node.py"
    script.write_text(
        textwrap.dedent(
            """
            import sys, rclpy, sibling
            print(__name__, sys.argv, sys.path[0], sibling.NAME, rclpy.__name__)
            sys.exit(int(sys.argv[1]))
            """
        )
    )
    done = ar4sim("python", str(script), "3", "--ros-args", "-r", "__node:=n", cwd=Path("/"))
    assert done.returncode == 3, done.stderr
    name, *rest = done.stdout.split(" ", 1)
    assert name == "__main__"
    argv = [str(script), "3", "--ros-args", "-r", "__node:=n"]
    assert rest[0].strip() == f"{argv} {tmp_path} sibling ar4sim.rclpy"


def test_python_prints_an_exception_from_the_script_frames_on(tmp_path: Path) -> None:
    script = tmp_path / "boom.py"
    script.write_text("def f():\n    raise ValueError('bad value')\n\nf()\n")
    done = ar4sim("python", str(script))
    assert done.returncode == 1
    lines = done.stderr.splitlines()
    assert lines[0] == "Traceback (most recent call last):"
    assert lines[1] == f'  File "{script}", line 4, in <module>'
    assert lines[-1] == "ValueError: bad value"
    assert "runpy" not in done.stderr and "ar4sim/cli" not in done.stderr


def test_python_exit_codes_and_missing_files(tmp_path: Path) -> None:
    script = tmp_path / "leave.py"
    script.write_text("import sys\nsys.exit('going away')\n")
    done = ar4sim("python", str(script))
    assert (done.returncode, done.stderr) == (1, "going away\n")
    done = ar4sim("python", str(tmp_path / "absent.py"))
    assert done.returncode == 2
    assert f"can't open file '{tmp_path / 'absent.py'}': No such file or directory" in done.stderr
    done = ar4sim("python")
    assert done.returncode == 2 and "give a SCRIPT or -m MODULE" in done.stderr


def test_python_runs_a_module(tmp_path: Path) -> None:
    tool = "import sys, rclpy\nprint(__name__, sys.argv[1:], rclpy.__name__)\n"
    (tmp_path / "tool.py").write_text(tool)
    done = ar4sim("python", "-m", "tool", "a", "-b", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "__main__ ['a', '-b'] ar4sim.rclpy"
    done = ar4sim("python", "-m", "no_such_tool", cwd=tmp_path)
    assert done.returncode == 1 and "No module named no_such_tool" in done.stderr


def test_python_ctrl_c_is_a_keyboard_interrupt(tmp_path: Path) -> None:
    script = tmp_path / "wait.py"
    script.write_text(
        textwrap.dedent(
            """
            import time
            print("waiting", flush=True)
            try:
                time.sleep(30)
            except KeyboardInterrupt:
                print("interrupted", flush=True)
                raise
            """
        )
    )
    proc = subprocess.Popen(
        [sys.executable, "-m", "ar4sim", "python", str(script)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "waiting"
    time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=20)
    assert out.strip() == "interrupted"
    assert err.splitlines()[-1] == "KeyboardInterrupt"
    assert proc.returncode == 130


def test_python_keeps_a_real_rclpy_unless_forced(real_rclpy: Path, tmp_path: Path) -> None:
    script = tmp_path / "who.py"
    script.write_text("import rclpy\nprint(getattr(rclpy, 'WHO', rclpy.__name__))\n")
    env = {"PYTHONPATH": str(real_rclpy)}
    done = ar4sim("python", str(script), env=env)
    assert done.stdout.strip() == "real" and "AR4SIM_RCLPY=ar4sim" in done.stderr
    done = ar4sim("python", "--force", str(script), env=env)
    assert done.stdout.strip() == "ar4sim.rclpy" and done.stderr == ""


def test_install_record_of_a_shadowed_install_removes_nothing() -> None:
    from ar4sim.rclpy.aliases import remove_aliases

    before = list(sys.meta_path)
    remove_aliases(RclpyAliases(active=False, shadowed_by="/somewhere/rclpy/__init__.py"))
    assert sys.meta_path == before
