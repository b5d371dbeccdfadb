"""ROS 2 Jazzy launch features in one file: run it with `ar4sim launch` (or `ros2 launch`).

    ar4sim launch docs/examples/launch_features/features.launch.py arm:=right

- FileContent reads greeting.txt, found beside this file;
- IfElseSubstitution and NotEqualsSubstitution pick a sentence from the `arm` argument;
- LaunchConfigurationNotEquals keeps a message to the right arm only;
- OnExecutionComplete answers the greeting's LogInfo once it has run;
- UnregisterEventHandler takes back a handler before the process it watches exits, so what
  it would have said never shows.
"""

import sys

from launch import LaunchDescription
from launch.actions import (
    DeclareLaunchArgument,
    ExecuteProcess,
    LogInfo,
    RegisterEventHandler,
    UnregisterEventHandler,
)
from launch.conditions import LaunchConfigurationNotEquals
from launch.event_handlers import OnExecutionComplete, OnProcessExit
from launch.substitutions import (
    FileContent,
    IfElseSubstitution,
    LaunchConfiguration,
    NotEqualsSubstitution,
    PathJoinSubstitution,
    ThisLaunchFileDir,
)


def generate_launch_description() -> LaunchDescription:
    arm = LaunchConfiguration("arm")
    greeting = LogInfo(
        msg=["greeting: ", FileContent(PathJoinSubstitution([ThisLaunchFileDir(), "greeting.txt"]))]
    )
    worker = ExecuteProcess(
        cmd=[sys.executable, "-c", "print('worker ran')"], name="worker", output="screen"
    )
    taken_back = RegisterEventHandler(
        OnProcessExit(target_action=worker, on_exit=[LogInfo(msg="never shown: unregistered")])
    )
    return LaunchDescription([
        DeclareLaunchArgument("arm", default_value="left", choices=["left", "right"],
                              description="which arm the messages are about"),
        RegisterEventHandler(
            OnExecutionComplete(target_action=greeting,
                                on_completion=[LogInfo(msg="the greeting has run")])
        ),
        greeting,
        LogInfo(msg=["side: ", IfElseSubstitution(NotEqualsSubstitution(arm, "left"),
                                                  "not the left arm", "the left arm")]),
        LogInfo(msg="to the right arm only", condition=LaunchConfigurationNotEquals("arm", "left")),
        taken_back,
        UnregisterEventHandler(taken_back.event_handler),
        worker,
    ])
