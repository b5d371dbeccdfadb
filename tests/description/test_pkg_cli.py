"""`ar4sim pkg` as ros2 pkg prints it, `ar4sim --version`, and the xacro command line."""

from __future__ import annotations

import importlib.metadata
import os
import re
import shutil
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from ar4sim.cli.main import main
from ar4sim.description.urdf import parse_urdf
from ar4sim.description.xacro import xacro_executable
from ar4sim.nodes.catalog import default_registry
from ar4sim.packages.index import builtin_prefix

SHIPPED_SHARE = builtin_prefix() / "share"
# Every package ar4sim answers for: those with executables, and those with only share files.
ANSWERED = sorted(
    set(default_registry().packages())
    | {d.name for d in SHIPPED_SHARE.iterdir() if (d / "package.xml").is_file()}
)


def ar4sim(*argv: str) -> subprocess.CompletedProcess[str]:
    """Run the installed `ar4sim` command (no user prefixes) and return what it did."""
    script = shutil.which("ar4sim", path=str(Path(sys.executable).parent))
    command = [script] if script else [sys.executable, "-m", "ar4sim"]
    env = {k: v for k, v in os.environ.items() if k != "AMENT_PREFIX_PATH"}
    return subprocess.run([*command, *argv], capture_output=True, text=True, timeout=60,
                          check=False, env=env)


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(["pkg", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_list(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "list")
    assert code == 0
    names = out.split()
    assert names == sorted(names)
    assert {"annin_ar4_description", "annin_ar4_driver", "annin_ar4_gazebo",
            "annin_ar4_moveit_config"} <= set(names)


def test_the_command_lists_every_package_it_answers_for() -> None:
    done = ar4sim("pkg", "list")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ANSWERED
    assert {"controller_manager", "robot_state_publisher", "rviz2", "ros_gz_sim",
            "ros_gz_bridge", "demo_nodes", "annin_ar4_multi_arm"} <= set(ANSWERED)


@pytest.mark.parametrize("name", ANSWERED)
def test_the_command_gives_prefix_share_and_xml_of(name: str) -> None:
    done = ar4sim("pkg", "prefix", name)
    assert (done.returncode, done.stdout, done.stderr) == (0, f"{builtin_prefix()}\n", "")
    done = ar4sim("pkg", "prefix", "--share", name)
    assert done.returncode == 0, done.stderr
    assert Path(done.stdout.strip()) == SHIPPED_SHARE / name
    assert Path(done.stdout.strip()).is_dir()
    done = ar4sim("pkg", "xml", name)
    assert done.returncode == 0, done.stderr
    assert done.stdout == (SHIPPED_SHARE / name / "package.xml").read_text(encoding="utf-8")
    root = ET.fromstring(done.stdout)
    assert (root.tag, root.get("format")) == ("package", "3")
    assert root.findtext("name") == name
    assert re.fullmatch(r"\d+\.\d+\.\d+", root.findtext("version") or "")
    for tag in ("description", "license", "maintainer"):
        assert (root.findtext(tag) or "").strip(), f"{name}/package.xml has no <{tag}>"
    maintainer = root.find("maintainer")
    assert maintainer is not None and maintainer.get("email")
    assert (root.findtext("export/build_type") or "") in ("ament_cmake", "ament_python")
    done = ar4sim("pkg", "xml", name, "--tag", "name")
    assert (done.returncode, done.stdout) == (0, f"{name}\n")


def test_the_command_lists_the_executables_it_runs() -> None:
    done = ar4sim("pkg", "executables", "controller_manager")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ["controller_manager ros2_control_node",
                                        "controller_manager spawner"]
    done = ar4sim("pkg", "executables", "--full-path", "rviz2")
    assert done.stdout == "rviz2 rviz2 ar4sim.nodes.rviz2.main:main\n"


def test_version_comes_from_the_package_metadata() -> None:
    done = ar4sim("--version")
    installed = importlib.metadata.version("ar4sim")
    assert (done.returncode, done.stdout, done.stderr) == (0, f"ar4sim {installed}\n", "")
    assert re.fullmatch(r"ar4sim \d+\.\d+\.\d+\n", done.stdout)
    pyproject = Path(__file__).resolve().parents[2] / "pyproject.toml"
    if pyproject.is_file():
        declared = tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]["version"]
        assert installed == declared, "reinstall ar4sim (make venv): its metadata is stale"


def test_prefix_and_share(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "prefix", "annin_ar4_description")
    assert (code, out.strip()) == (0, str(builtin_prefix()))
    code, out, _ = run_cli(capsys, "prefix", "--share", "annin_ar4_driver")
    assert Path(out.strip()) == builtin_prefix() / "share" / "annin_ar4_driver"


def test_unknown_package(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(capsys, "prefix", "annin_ar5")
    assert code == 1 and out == ""
    assert "package 'annin_ar5' not found" in err and "AMENT_PREFIX_PATH" in err
    assert run_cli(capsys, "xml", "annin_ar5")[0] == 1


def test_xml_and_tag(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "xml", "annin_ar4_gazebo")
    assert code == 0 and "<name>annin_ar4_gazebo</name>" in out
    code, out, _ = run_cli(capsys, "xml", "annin_ar4_description", "--tag", "name")
    assert out.split() == ["annin_ar4_description"]


def test_executables_come_from_the_registry(capsys: pytest.CaptureFixture[str]) -> None:
    from ar4sim.nodes.catalog import default_registry

    registry = default_registry()
    code, out, _ = run_cli(capsys, "executables")
    assert code == 0
    expected = [f"{p} {e}" for p in registry.packages() for e in registry.executables(p)]
    assert out.splitlines() == expected
    code, out, _ = run_cli(capsys, "executables", "annin_ar4_description")
    assert (code, out) == (0, "")


def test_executables_installed_in_a_user_package_are_listed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    markers = tmp_path / "share" / "ament_index" / "resource_index" / "packages"
    markers.mkdir(parents=True)
    (markers / "my_cell").touch()
    (tmp_path / "lib" / "my_cell").mkdir(parents=True)
    tool = tmp_path / "lib" / "my_cell" / "calibrate"
    tool.write_text("#!/bin/sh\n")
    tool.chmod(0o755)
    (tmp_path / "lib" / "my_cell" / "notes.txt").write_text("not executable")
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path))
    assert run_cli(capsys, "executables", "my_cell")[:2] == (0, "my_cell calibrate\n")
    assert run_cli(capsys, "executables", "--full-path", "my_cell")[1] == (
        f"my_cell calibrate {tool}\n"
    )
    assert "my_cell calibrate" in run_cli(capsys, "executables")[1].splitlines()


def test_the_documented_xacro_command_line(capsys: pytest.CaptureFixture[str]) -> None:
    _, prefix, _ = run_cli(capsys, "prefix", "annin_ar4_description")
    path = f"{prefix.strip()}/share/annin_ar4_description/urdf/ar_gazebo.urdf.xacro"
    done = subprocess.run(
        [xacro_executable(), path, "ar_model:=mk3", "namespace:=/left",
         "simulation_controllers:=/tmp/c.yaml"],
        capture_output=True, text=True, timeout=60, check=False,
    )
    assert done.returncode == 0, done.stderr
    urdf = parse_urdf(done.stdout)
    assert urdf.gazebo_plugins[0].namespace == "/left"
