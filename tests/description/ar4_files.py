"""The AR4 description files, expanded once per argument set for the tests of this folder."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from ar4sim.description.xacro import process_xacro
from ar4sim.packages.index import get_package_share_directory

MODELS = ("mk1", "mk2", "mk3")


def description_file(name: str) -> Path:
    """Return a file of annin_ar4_description/urdf."""
    return get_package_share_directory("annin_ar4_description") / "urdf" / name


def srdf_file() -> Path:
    """Return the SRDF xacro of annin_ar4_moveit_config."""
    return get_package_share_directory("annin_ar4_moveit_config") / "srdf" / "ar.srdf.xacro"


@lru_cache(maxsize=32)
def expand(name: str, args: tuple[tuple[str, str], ...]) -> str:
    """Return the URDF text of description file `name` with xacro arguments `args`."""
    return process_xacro(description_file(name), dict(args))


def gazebo_urdf(model: str = "mk3", namespace: str = "/left") -> str:
    """Return ar_gazebo.urdf.xacro expanded the way the seed's launch file expands it."""
    return expand(
        "ar_gazebo.urdf.xacro",
        (("ar_model", model), ("namespace", namespace), ("simulation_controllers", "/tmp/c.yaml")),
    )


@lru_cache(maxsize=8)
def srdf(model: str = "mk3", tf_prefix: str = "") -> str:
    """Return the SRDF text for `model`."""
    return process_xacro(srdf_file(), {"name": model, "tf_prefix": tf_prefix})


def moveit_parameters(name: str, tf_prefix: str = "") -> dict[str, Any]:
    """Return the move_group parameters of annin_ar4_moveit_config/config/`name`.

    joint_limits.yaml and controllers.yaml are ROS parameter files for `/**/move_group` with
    `$(var tf_prefix)` in their names, as the launch file hands them over; this reads them the
    same way, for a test that builds a scene or a node's parameters from them.
    """
    path = get_package_share_directory("annin_ar4_moveit_config") / "config" / name
    document = yaml.safe_load(path.read_text().replace("$(var tf_prefix)", tf_prefix))
    parameters: dict[str, Any] = document["/**/move_group"]["ros__parameters"]
    return parameters
