"""Package look-ups: ar4sim's own share folders, a user's prefix, and the ament_index_python API."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import ament_index_python
from ament_index_python.packages import (
    PackageNotFoundError,
    get_package_prefix,
    get_package_share_directory,
    get_packages_with_prefixes,
)
from ar4sim.description.xacro import run_xacro
from ar4sim.nodes.catalog import default_registry
from ar4sim.packages import index

SHIPPED_SHARE = index.builtin_prefix() / "share"
MARKERS = SHIPPED_SHARE / "ament_index" / "resource_index" / "packages"
SHARE_PACKAGES = {d.name for d in SHIPPED_SHARE.iterdir() if (d / "package.xml").is_file()}
OWN = tuple(sorted(SHARE_PACKAGES | set(default_registry().packages())))


def make_user_prefix(root: Path, name: str, files: dict[str, str]) -> Path:
    """Create an ament-style prefix holding package `name` with `files` in its share folder."""
    markers = root / "share" / "ament_index" / "resource_index" / "packages"
    markers.mkdir(parents=True, exist_ok=True)
    (markers / name).write_text("")
    for rel, text in files.items():
        path = root / "share" / name / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


def test_the_shipped_share_folders_are_the_index() -> None:
    markers = {m.name for m in MARKERS.iterdir() if m.is_file()}
    unindexed = sorted(SHARE_PACKAGES - markers)
    assert not unindexed, f"add an empty file {MARKERS.relative_to(SHIPPED_SHARE.parent)}/<name>"\
        f" for {unindexed}"
    assert not markers - SHARE_PACKAGES, "a marker without share/<name>/package.xml"
    folders = {d.name for d in SHIPPED_SHARE.iterdir() if d.is_dir()} - {"ament_index"}
    assert folders == SHARE_PACKAGES, "a share folder without package.xml"


def test_every_package_with_executables_is_a_shipped_package() -> None:
    missing = sorted(set(default_registry().packages()) - SHARE_PACKAGES)
    assert not missing, (
        f"nodes/catalog.py names {missing}: give each share/<name>/package.xml and an "
        "ament_index marker, so that `ar4sim pkg` and ament_index_python find it"
    )


@pytest.mark.parametrize("name", OWN)
def test_own_packages_have_share_folders_with_package_xml(name: str) -> None:
    share = Path(get_package_share_directory(name))
    assert isinstance(get_package_share_directory(name), str)
    assert share == index.get_package_share_directory(name)
    assert (share / "package.xml").is_file()
    assert f"<name>{name}</name>" in (share / "package.xml").read_text()
    assert name in get_packages_with_prefixes()
    assert Path(get_package_prefix(name)) / "share" / name == share


def test_the_shipped_files_are_where_launch_files_look() -> None:
    share = Path(get_package_share_directory("annin_ar4_description"))
    for rel in ("urdf/ar.urdf.xacro", "urdf/ar_gazebo.urdf.xacro", "urdf/ar_macro.xacro",
                "urdf/ar_gripper_macro.xacro", "urdf/ar.ros2_control.xacro",
                "urdf/ar_gripper.ros2_control.xacro", "config/mk1.yaml", "config/mk2.yaml",
                "config/mk3.yaml"):
        assert (share / rel).is_file(), rel
    driver = Path(get_package_share_directory("annin_ar4_driver"))
    for rel in ("config/controllers.yaml", "config/driver.yaml", "config/gripper_driver.yaml",
                "config/joint_offsets/mk1.yaml", "config/joint_offsets/mk2.yaml",
                "config/joint_offsets/mk3.yaml"):
        assert (driver / rel).is_file(), rel
    assert (Path(get_package_share_directory("annin_ar4_gazebo")) / "worlds/empty.world").is_file()


def test_unknown_package_is_a_key_error_naming_the_prefixes() -> None:
    with pytest.raises(PackageNotFoundError) as caught:
        get_package_share_directory("no_such_package")
    assert isinstance(caught.value, KeyError)
    assert "no_such_package" in str(caught.value)
    assert "AMENT_PREFIX_PATH" in str(caught.value)
    assert ament_index_python.PackageNotFoundError is index.PackageNotFoundError


def test_a_user_package_on_ament_prefix_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch)\
        -> None:
    prefix = make_user_prefix(tmp_path / "install", "my_cell", {"package.xml": "<package/>"})
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(prefix))
    assert get_package_share_directory("my_cell") == str(prefix / "share" / "my_cell")
    assert get_packages_with_prefixes()["my_cell"] == str(prefix)
    # The user's prefix comes first, the shipped packages stay visible.
    assert get_packages_with_prefixes()["annin_ar4_driver"] == str(index.builtin_prefix())


def test_a_user_prefix_overrides_a_shipped_package(tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    prefix = make_user_prefix(tmp_path, "annin_ar4_gazebo", {"worlds/empty.world": "<sdf/>"})
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(prefix))
    assert get_package_share_directory("annin_ar4_gazebo") == str(
        prefix / "share" / "annin_ar4_gazebo"
    )


def test_xacro_program_finds_a_user_package(tmp_path: Path) -> None:
    prefix = make_user_prefix(
        tmp_path,
        "my_cell",
        {"urdf/cell.urdf.xacro": (
            '<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="cell">\n'
            '  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_macro.xacro"/>\n'
            '  <link name="world"/>\n'
            '  <xacro:ar_robot ar_model="mk2" tf_prefix="cell_" parent="world">\n'
            '    <origin xyz="1 0 0" rpy="0 0 0"/>\n'
            '  </xacro:ar_robot>\n'
            '  <link name="$(find my_cell)"/>\n'
            '</robot>\n'
        )},
    )
    env = dict(os.environ, AMENT_PREFIX_PATH=str(prefix))
    text = run_xacro(prefix / "share/my_cell/urdf/cell.urdf.xacro", environ=env)
    assert f'<link name="{prefix}/share/my_cell"/>' in text
    assert '<link name="cell_link_6">' in text
