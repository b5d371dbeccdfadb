"""`-p`: the entity tree, evaluated nowhere, with the namespaces nodes will get."""

from ar4sim.launch.actions import GroupAction, LogInfo, RegisterEventHandler, TimerAction
from ar4sim.launch.conditions import IfCondition
from ar4sim.launch.event_handlers import OnProcessExit
from ar4sim.launch.introspection import format_launch_description
from ar4sim.launch.launch_description import LaunchDescription
from ar4sim.launch.launch_ros.actions import Node, PushRosNamespace
from ar4sim.launch.substitutions import Command, LaunchConfiguration


def test_tree_shows_structure_namespaces_conditions_and_handlers() -> None:
    worker = Node(package="p", executable="w", name="worker")
    tree = format_launch_description(
        LaunchDescription(
            [
                GroupAction(
                    [
                        PushRosNamespace("left"),
                        Node(package="p", executable="e", namespace="sub"),
                        Node(package="p", executable="f", namespace=LaunchConfiguration("ns")),
                    ]
                ),
                worker,
                RegisterEventHandler(
                    OnProcessExit(target_action=worker, on_exit=[LogInfo(msg="worker done")])
                ),
                TimerAction(period=2.0, actions=[LogInfo(msg="later")]),
                LogInfo(msg=Command("rm -rf /"), condition=IfCondition(LaunchConfiguration("x"))),
            ]
        )
    )
    lines = tree.splitlines()
    assert lines[0] == "LaunchDescription"
    assert "│   ├── PushRosNamespace('left')" in lines[2]
    assert "executable='e', namespace='/left/sub'" in lines[3]
    assert "namespace=LaunchConfig('ns')" in lines[4]
    assert "name='worker', namespace='/'" in lines[5]
    assert "(OnProcessExit(Node(package='p'" in lines[7] and "LogInfo('worker done')" in lines[7]
    assert "(after '2.0' s) LogInfo('later')" in lines[9]
    assert lines[10] == (
        "└── LogInfo(Command('rm -rf /'))  [only if IfCondition(LaunchConfig('x'))]"
    )
