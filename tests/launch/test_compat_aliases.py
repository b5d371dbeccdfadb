"""`import launch` and friends resolve to ar4sim while a launch file loads, and only then."""

import sys
from pathlib import Path

from ar4sim.launch.compat_aliases import ros_launch_aliases, target_of
from ar4sim.launch.launch_description_sources import (
    get_launch_description_from_python_launch_file,
)


def test_names_map_to_ar4sim_modules() -> None:
    assert target_of("launch") == "ar4sim.launch"
    assert target_of("launch.actions") == "ar4sim.launch.actions"
    assert target_of("launch_ros.actions") == "ar4sim.launch.launch_ros.actions"
    assert target_of("launcher") is None and target_of("ament_index_python") is None


def not_ours(name: str) -> bool:
    """Return whether sys.modules holds no ar4sim alias under `name`."""
    module = sys.modules.get(name)
    return module is None or not module.__name__.startswith("ar4sim.")


def test_aliases_exist_only_inside_the_block() -> None:
    assert not_ours("launch")
    with ros_launch_aliases():
        import launch.substitution
        import launch_ros.parameter_descriptions
        from launch.actions import DeclareLaunchArgument
        from launch_ros.actions import Node

        import ar4sim.launch.actions
        import ar4sim.launch.launch_ros.actions
        import launch

        assert launch.LaunchDescription is ar4sim.launch.LaunchDescription
        assert DeclareLaunchArgument is ar4sim.launch.actions.DeclareLaunchArgument
        assert Node is ar4sim.launch.launch_ros.actions.Node
        assert launch.substitution.Substitution.__module__ == "ar4sim.launch.substitution"
        assert launch_ros.parameter_descriptions.ParameterFile is not None
        with ros_launch_aliases():  # nested blocks share the outer one
            import launch.conditions  # noqa: F401
    assert not_ours("launch") and not_ours("launch.actions") and not_ours("launch_ros")
    assert ar4sim.launch.__spec__.name == "ar4sim.launch"


def test_an_earlier_launch_module_is_set_aside_and_restored() -> None:
    import types

    other = types.ModuleType("launch")
    sys.modules["launch"] = other
    try:
        with ros_launch_aliases():
            import launch

            assert launch.__name__ == "ar4sim.launch"
        assert sys.modules["launch"] is other
    finally:
        del sys.modules["launch"]


def test_seed_file_loads_with_its_own_substitution_subclass(shared_fixtures: Path) -> None:
    description = get_launch_description_from_python_launch_file(
        str(shared_fixtures / "gazebo.launch.py")
    )
    from ar4sim.launch.launch_ros.actions import Node
    from ar4sim.launch.substitution import Substitution

    subs = [
        sub
        for entity in description.entities
        if isinstance(entity, Node)
        for argument in entity.node_arguments
        for sub in argument
        if type(sub).__name__ == "ControllerConfigSubstitution"
    ]
    assert len(subs) == 4
    assert subs and all(isinstance(s, Substitution) for s in subs)
    assert not_ours("launch")
