"""The launch files ar4sim ships: ros_gz_sim's gz_sim.launch.py and annin_ar4_multi_arm's."""

from collections.abc import Callable

from ar4sim.launch.actions import IncludeLaunchDescription
from ar4sim.launch.launch_description_sources import PythonLaunchDescriptionSource
from ar4sim.launch.launch_ros.substitutions import FindPackageShare
from ar4sim.launch.substitutions import PathJoinSubstitution
from ar4sim.nodes.catalog import BUILTIN
from ar4sim.nodes.registry import Executable, ExecutableRegistry

Runner = Callable[..., tuple[int, str]]


def gz_sim(**arguments: str) -> IncludeLaunchDescription:
    path = PathJoinSubstitution([FindPackageShare("ros_gz_sim"), "launch", "gz_sim.launch.py"])
    return IncludeLaunchDescription(
        PythonLaunchDescriptionSource(path), launch_arguments=list(arguments.items())
    )


def without_world_server() -> ExecutableRegistry:
    return ExecutableRegistry(
        e for e in BUILTIN if (e.package, e.name) != ("ros_gz_sim", "gz_server")
    )


def with_failing_world_server() -> ExecutableRegistry:
    entries = [e for e in BUILTIN if (e.package, e.name) != ("ros_gz_sim", "gz_server")]
    entries.append(Executable("ros_gz_sim", "gz_server", "ar4sim.launch.testing.echo:main"))
    return ExecutableRegistry(entries)


def test_gz_sim_without_a_world_server_only_says_so(run_launch: Runner) -> None:
    code, out = run_launch(gz_sim(gz_args="-r empty.world"), registry=without_world_server())
    assert code == 0, out
    assert "no world server exists yet" in out and "-r empty.world" in out


def test_gz_sim_on_exit_shutdown_stops_the_launch(run_launch: Runner) -> None:
    code, out = run_launch(
        gz_sim(gz_args="--exit 2", on_exit_shutdown="True"), registry=with_failing_world_server()
    )
    assert code == 0  # a Shutdown ends a launch with 0, as in ROS 2
    assert 'echo {"argv": ["--exit", "2"' in out
    assert "process gz_server-1 exited with code 2" in out


def test_gz_sim_without_on_exit_shutdown_keeps_going(run_launch: Runner) -> None:
    code, out = run_launch(gz_sim(gz_args="--exit 2"), registry=with_failing_world_server())
    assert code == 0, out
    assert "exit code 2" in out and "shutting down" not in out
