"""annin_ar4_multi_arm/launch/moveit.launch.py: its arguments, its tree, and what each node gets.

The launch is evaluated dry (no node runs): every Node is resolved to its command line, and the
parameters files on it are read the way a node reads `--params-file`, so the test sees the
flattened parameters each move_group and rviz2 would start with.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from ament_index_python.packages import get_package_share_directory
from ar4sim.graph.param_files import node_pattern_matches, parse_params_yaml
from ar4sim.launch.actions.declare_launch_argument import DeclareLaunchArgument
from ar4sim.launch.compat_aliases import ros_launch_aliases
from ar4sim.launch.execution.runtime import LaunchRuntime
from ar4sim.launch.launch_context import LaunchContext
from ar4sim.launch.launch_description import LaunchDescription
from ar4sim.launch.launch_ros.actions.node import Node
from ar4sim.nodes.catalog import default_registry
from ar4sim.nodes.registry import Executable

MOVE_GROUP = ("moveit_ros_move_group", "move_group")


def _description(package: str, name: str) -> LaunchDescription:
    path = Path(get_package_share_directory(package)) / "launch" / name
    with ros_launch_aliases():
        spec = importlib.util.spec_from_file_location(f"launch_under_test_{package}", path)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        description = module.generate_launch_description()
    assert isinstance(description, LaunchDescription)
    return description


class ResolvedNode:
    """One node of the launch as it would start: command line and the parameters files on it."""

    def __init__(self, node: Node, command: list[str]) -> None:
        self.package = node.package_name
        self.executable = node.executable_name
        self.namespace = node.expanded_node_namespace or "/"
        self.command = command
        files = [command[i + 1] for i, w in enumerate(command) if w == "--params-file"]
        # Read now: the files live in the run's scratch folder, gone once the runtime closes.
        self.params_texts = [(path, Path(path).read_text(encoding="utf-8")) for path in files]
        self.remaps = [command[i + 1] for i, w in enumerate(command) if w == "-r"]

    @property
    def fq_name(self) -> str:
        """The node's full name (its executable's default name in its namespace)."""
        return self.namespace.rstrip("/") + "/" + self.executable

    def parameters(self, skip: tuple[str, ...] = ()) -> dict[str, Any]:
        """The flattened parameters of its files for this node, later files winning."""
        result: dict[str, Any] = {}
        for path, text in self.params_texts:
            if any(word in text for word in skip):
                continue
            for pattern, values in parse_params_yaml(text, path).items():
                if node_pattern_matches(pattern, self.fq_name):
                    result.update(values)
        return result


def _resolve(description: LaunchDescription, tmp: Path, **arguments: str) -> list[ResolvedNode]:
    registry = default_registry()
    if MOVE_GROUP not in registry:
        # Resolving needs a registered executable; what runs is not looked at here.
        registry.register(Executable(*MOVE_GROUP, "ar4sim.launch.testing.idle:main"))
    context = LaunchContext()
    context.runtime = LaunchRuntime(log_dir=tmp, registry=registry)
    context.launch_configurations.update(arguments)
    try:
        resolved = []
        for entity in description.entities:
            if isinstance(entity, DeclareLaunchArgument):
                entity.visit(context)
            elif isinstance(entity, Node):
                resolved.append(ResolvedNode(entity, entity.perform_command(context)))
        return resolved
    finally:
        context.runtime.close()


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> Iterator[list[ResolvedNode]]:
    description = _description("annin_ar4_multi_arm", "moveit.launch.py")
    yield _resolve(description, tmp_path_factory.mktemp("moveit_launch"))


def _ar4sim(*words: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ar4sim", *words], capture_output=True,
                          text=True, timeout=60, check=False)


def test_show_arguments_lists_the_four_of_upstream() -> None:
    shown = _ar4sim("launch", "annin_ar4_multi_arm", "moveit.launch.py", "-s")
    assert shown.returncode == 0, shown.stderr
    text = shown.stdout
    for name, default in (("use_sim_time", "True"), ("include_gripper", "True"),
                          ("ar_model", "mk3"), ("tf_prefix", "")):
        assert f"'{name}':" in text and f"(default: '{default}')" in text
    assert "['True', 'False']" in text and "['mk1', 'mk2', 'mk3']" in text


def test_print_shows_a_move_group_and_an_rviz_per_arm() -> None:
    printed = _ar4sim("launch", "annin_ar4_multi_arm", "moveit.launch.py", "-p")
    assert printed.returncode == 0, printed.stderr
    lines = [line for line in printed.stdout.splitlines() if "Node(" in line]
    assert len(lines) == 4
    for arm in ("/left", "/right"):
        assert any("executable='move_group'" in x and f"namespace='{arm}'" in x for x in lines)
        assert any("executable='rviz2'" in x and f"moveit_{arm[1:]}.rviz" in x for x in lines)


def test_each_arm_gets_move_group_and_rviz_with_the_tf_remaps(nodes: list[ResolvedNode]) -> None:
    found = sorted((n.package, n.executable, n.namespace) for n in nodes)
    assert found == [("moveit_ros_move_group", "move_group", "/left"),
                     ("moveit_ros_move_group", "move_group", "/right"),
                     ("rviz2", "rviz2", "/left"), ("rviz2", "rviz2", "/right")]
    for node in nodes:
        assert "/tf:=tf" in node.remaps and "/tf_static:=tf_static" in node.remaps
        assert f"__ns:={node.namespace}" in node.remaps


def test_rviz_gets_its_arms_config_and_the_viewer_accepts_the_command(
        nodes: list[ResolvedNode]) -> None:
    from ar4sim.nodes.rviz2.main import parse_args

    for node in (n for n in nodes if n.executable == "rviz2"):
        options = parse_args(node.command[1:])
        config = Path(options.display_config)
        assert config.name == f"moveit_{node.namespace[1:]}.rviz" and config.is_file()
        assert f"Move Group Namespace: {node.namespace}" in config.read_text(encoding="utf-8")
        params = node.parameters()
        assert sorted(params) == sorted(
            [p for p in params if not p.startswith(("trajectory_execution", "moveit_"))])
        assert params["use_sim_time"] is True and params["planning_pipelines"] == ["ompl"]
        assert "<robot" in params["robot_description_semantic"]


def _move_group(nodes: list[ResolvedNode], arm: str) -> ResolvedNode:
    return next(n for n in nodes if n.executable == "move_group" and n.namespace == arm)


# The parameter files joint_limits.yaml and controllers.yaml are checked on their own below.
_FILES = ("joint_limits:", "moveit_simple_controller_manager:")


@pytest.mark.parametrize("arm", ["/left", "/right"])
def test_move_group_parameters_hold_the_values_of_the_example(
        nodes: list[ResolvedNode], arm: str) -> None:
    params = _move_group(nodes, arm).parameters(skip=_FILES)
    urdf, srdf = params["robot_description"], params["robot_description_semantic"]
    assert '<robot name="mk3"' in urdf and "gripper_jaw1_joint" in urdf
    assert '<robot name="mk3"' in srdf and 'group name="ar_manipulator"' in srdf
    assert 'name="upright"' in srdf
    kin = "robot_description_kinematics.ar_manipulator."
    assert params[kin + "kinematics_solver"] == "kdl_kinematics_plugin/KDLKinematicsPlugin"
    assert params[kin + "kinematics_solver_search_resolution"] == 0.005
    assert params[kin + "kinematics_solver_timeout"] == 0.005
    assert params[kin + "kinematics_solver_attempts"] == 3
    assert params["default_planning_pipeline"] == "ompl"
    assert params["planning_pipelines"] == ["ompl"]
    assert params["ompl.planning_plugins"] == ["ompl_interface/OMPLPlanner"]
    assert params["ompl.ar_manipulator.default_planner_config"] == "RRTConnectkConfigDefault"
    assert params["ompl.ar_manipulator.longest_valid_segment_fraction"] == 0.01
    assert len(params["ompl.ar_manipulator.planner_configs"]) == 11
    assert params["ompl.planner_configs.RRTConnectkConfigDefault.type"] == "geometric::RRTConnect"
    assert params["moveit_manage_controllers"] is False
    assert params["trajectory_execution.allowed_execution_duration_scaling"] == 1.2
    assert params["trajectory_execution.allowed_goal_duration_margin"] == 0.5
    assert params["trajectory_execution.allowed_start_tolerance"] == 0.01
    assert params["moveit_controller_manager"] == (
        "moveit_simple_controller_manager/MoveItSimpleControllerManager")
    for flag in ("publish_planning_scene", "publish_geometry_updates", "publish_state_updates",
                 "publish_transforms_updates", "publish_robot_description_semantic",
                 "use_sim_time"):
        assert params[flag] is True, flag


def test_launch_arguments_reach_the_descriptions(tmp_path: Path) -> None:
    nodes = _resolve(_description("annin_ar4_multi_arm", "moveit.launch.py"), tmp_path,
                     ar_model="mk1", include_gripper="False", use_sim_time="False")
    params = _move_group(nodes, "/right").parameters(skip=_FILES)
    assert '<robot name="mk1"' in params["robot_description"]
    assert "gripper_jaw1_joint" not in params["robot_description"]
    assert 'group name="ar_gripper"' not in params["robot_description_semantic"]
    assert params["use_sim_time"] is False  # the launch argument comes last and wins


def test_move_group_gets_joint_limits_and_controllers_from_the_config_files(
        nodes: list[ResolvedNode]) -> None:
    params = _move_group(nodes, "/left").parameters()
    limits = "robot_description_planning.joint_limits."
    assert params[limits + "joint_1.max_velocity"] == 1.0472
    assert params[limits + "joint_6.max_acceleration"] == 0.5236
    assert params[limits + "gripper_jaw1_joint.max_velocity"] == 0.05
    manager = "moveit_simple_controller_manager."
    assert params[manager + "controller_names"] == ["joint_trajectory_controller",
                                                     "gripper_controller"]
    assert params[manager + "joint_trajectory_controller.action_ns"] == "follow_joint_trajectory"
    assert params[manager + "gripper_controller.joints"] == ["gripper_jaw1_joint"]
