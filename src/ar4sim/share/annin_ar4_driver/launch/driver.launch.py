"""The real AR4 from its boards: the controller manager on the Teensy and Nano, as upstream.

`robot_description` is `annin_ar4_driver/urdf/ar.urdf.xacro` with the launch arguments;
`ros2_control_node` runs the manager on the wall clock with `config/controllers.yaml` (its
`$(var tf_prefix)` filled in), robot_state_publisher publishes the transforms, and the spawners
start the trajectory controller, the gripper controller (with the gripper) and the joint state
broadcaster on /controller_manager, patient for 120 s because calibration runs first.
Besides upstream's arguments, `guard` and `assume_calibrated` reach the arm's guard; both are
safe by default and only their exact sentences switch a check off.
`sim_twin:=True` also starts `sim_twin.launch.py` in a process of its own: a simulated AR4 under
`/twin` whose joints follow the measured `/joint_states`, for a viewer to show beside the arm.
"""

import sys

from launch.actions import DeclareLaunchArgument, ExecuteProcess
from launch.conditions import IfCondition
from launch.substitutions import (
    Command,
    FindExecutable,
    LaunchConfiguration,
    PathJoinSubstitution,
)
from launch_ros.actions import Node
from launch_ros.descriptions import ParameterFile
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import FindPackageShare

from launch import LaunchDescription


def spawner(controller, condition=None):
    """A spawner of `controller` on the root controller manager."""
    return Node(package="controller_manager", executable="spawner",
                arguments=[controller, "-c", "/controller_manager",
                           "--controller-manager-timeout", "120"],
                condition=condition)


def generate_launch_description():
    serial_port = LaunchConfiguration("serial_port")
    calibrate = LaunchConfiguration("calibrate")
    tf_prefix = LaunchConfiguration("tf_prefix")
    include_gripper = LaunchConfiguration("include_gripper")
    arduino_serial_port = LaunchConfiguration("arduino_serial_port")
    ar_model = LaunchConfiguration("ar_model")
    robot_description = {"robot_description": ParameterValue(Command([
        PathJoinSubstitution([FindExecutable(name="xacro")]), " ",
        PathJoinSubstitution([FindPackageShare("annin_ar4_driver"), "urdf", "ar.urdf.xacro"]),
        " ar_model:=", ar_model,
        " serial_port:=", serial_port,
        " calibrate:=", calibrate,
        " tf_prefix:=", tf_prefix,
        " include_gripper:=", include_gripper,
        " arduino_serial_port:=", arduino_serial_port,
        " guard:=", LaunchConfiguration("guard"),
        " assume_calibrated:=", LaunchConfiguration("assume_calibrated"),
    ]), value_type=str)}
    controllers = ParameterFile(
        PathJoinSubstitution([FindPackageShare("annin_ar4_driver"), "config",
                              "controllers.yaml"]),
        allow_substs=True)
    return LaunchDescription([
        DeclareLaunchArgument("serial_port", default_value="/dev/ttyACM0",
                              description="Serial port to connect to the robot"),
        DeclareLaunchArgument("calibrate", default_value="True", choices=["True", "False"],
                              description="Calibrate the robot on startup"),
        DeclareLaunchArgument("tf_prefix", default_value="",
                              description="Prefix for AR4 tf_tree"),
        DeclareLaunchArgument("include_gripper", default_value="True",
                              choices=["True", "False"],
                              description="Run the servo gripper"),
        DeclareLaunchArgument("arduino_serial_port", default_value="/dev/ttyUSB0",
                              description="Serial port of the Arduino nano for the servo gripper"),
        DeclareLaunchArgument("ar_model", default_value="mk3", choices=["mk1", "mk2", "mk3"],
                              description="Model of AR4"),
        DeclareLaunchArgument("guard", default_value="on",
                              choices=["on", "off-i-accept-the-risk"],
                              description="ar4sim's guard in front of the arm; only the exact "
                                          "sentence switches it off"),
        DeclareLaunchArgument("assume_calibrated", default_value="no",
                              choices=["no", "yes-calibrated-since-power-on"],
                              description="Assert that the Teensy stayed powered since its last "
                                          "calibration (allows motion without calibrate:=True)"),
        Node(package="controller_manager", executable="ros2_control_node",
             parameters=[controllers, {"tf_prefix": tf_prefix}],
             remappings=[("~/robot_description", "robot_description")],
             output="screen"),
        Node(package="robot_state_publisher", executable="robot_state_publisher",
             output="both", parameters=[robot_description]),
        spawner("joint_trajectory_controller"),
        spawner("gripper_controller", IfCondition(include_gripper)),
        spawner("joint_state_broadcaster"),
        DeclareLaunchArgument("sim_twin", default_value="False", choices=["True", "False"],
                              description="Also run a simulated AR4 (namespace /twin) that "
                                          "follows the measured joints, for the viewer"),
        # Its own OS process: the twin's physics and follower never take the interpreter from
        # the control loop above; it only reads /joint_states.
        ExecuteProcess(
            cmd=[sys.executable, "-m", "ar4sim", "launch", "annin_ar4_driver",
                 "sim_twin.launch.py", ["ar_model:=", ar_model], ["tf_prefix:=", tf_prefix],
                 ["include_gripper:=", include_gripper]],
            name="sim_twin", output="screen",
            condition=IfCondition(LaunchConfiguration("sim_twin"))),
    ])
