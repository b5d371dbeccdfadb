"""`ar4sim pkg` as ros2 pkg prints it, and the xacro command line built from its output."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from ar4sim.cli.main import main
from ar4sim.description.urdf import parse_urdf
from ar4sim.description.xacro import xacro_executable
from ar4sim.packages.index import builtin_prefix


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
