"""The executables ar4sim ships, each as (package, executable) → "module:function".

Add one line per executable; `default_registry()` builds the lookup from this list. A package new
here also needs `share/<package>/package.xml` and its marker in `share/ament_index/`, so that
`ar4sim pkg` and ament_index_python find it (the package index tests fail until it has them).
"""

from __future__ import annotations

from ar4sim.nodes.registry import Executable, ExecutableRegistry

BUILTIN: tuple[Executable, ...] = (
    Executable("demo_nodes", "talker", "ar4sim.nodes.demo_nodes.talker:main",
               description="publish 'Hello World: N' on chatter"),
    Executable("demo_nodes", "listener", "ar4sim.nodes.demo_nodes.listener:main",
               description="log what is heard on chatter"),
    Executable("lifecycle", "lifecycle_talker", "ar4sim.nodes.lifecycle.talker:main",
               description="a managed talker on lifecycle_chatter, publishing while active"),
    Executable("rclcpp_components", "component_container",
               "ar4sim.nodes.rclcpp_components.component_container:main",
               description="load registered executables as composable nodes (LoadNode service)"),
    Executable("ar4sim_testing", "idle", "ar4sim.launch.testing.idle:main",
               named_args=("label",), description="wait for shutdown (launch tests, bench)"),
    Executable("ar4sim_testing", "echo", "ar4sim.launch.testing.echo:main",
               named_args=("greeting", "count"), description="print argv and named args as JSON"),
    Executable("ar4sim_testing", "stubborn", "ar4sim.launch.testing.stubborn:main",
               description="ignore shutdown for 3 s (launch tests of the kill timeout)"),
    Executable("controller_manager", "spawner", "ar4sim.nodes.controller_manager.spawner:main",
               named_args=("controller_name", "controller_manager", "params_file"),
               description="load, configure and activate controllers on a controller manager",
               task=True, prepare="ar4sim.nodes.controller_manager.spawner:prepare"),
    Executable("controller_manager", "ros2_control_node",
               "ar4sim.nodes.controller_manager.ros2_control_node:main",
               description="a controller manager driven by the wall clock"),
    Executable("ros_gz_sim", "gz_server", "ar4sim.nodes.ros_gz_sim.gz_server:main",
               description="the simulated world: `-r -v 4 WORLD_FILE` as `gz sim` takes them"),
    Executable("ros_gz_sim", "create", "ar4sim.nodes.ros_gz_sim.create:main",
               named_args=("name", "topic", "x", "y", "z", "R", "P", "Y", "file", "string",
                           "world", "allow_renaming"),
               description="spawn a URDF or SDF model into the running world", task=True),
    Executable("ros_gz_bridge", "parameter_bridge",
               "ar4sim.nodes.ros_gz_bridge.parameter_bridge:main", named_args=("arguments",),
               description="bridge Gazebo topics (TOPIC@ROS_TYPE[GZ_TYPE) that the world offers"),
    Executable("robot_state_publisher", "robot_state_publisher",
               "ar4sim.nodes.robot_state_publisher.node:main",
               description="tf of a URDF robot from its joint states"),
    Executable("rviz2", "rviz2", "ar4sim.nodes.rviz2.main:main",
               description="the web viewer of every robot on the graph (prints its address)"),
    Executable("moveit_ros_move_group", "move_group",
               "ar4sim.nodes.moveit_ros_move_group.node:main",
               description="motion planning and execution of one arm, aware of the other arms"),
    Executable("moveit_servo", "servo_node", "ar4sim.nodes.moveit_servo.node:main",
               description="real-time jogging of one arm from twist, joint jog or pose commands"),
    Executable("joy", "joy_node", "ar4sim.nodes.joy.node:main",
               description="a gamepad on joy (sensor_msgs/Joy) in joy_node's Xbox order, via SDL2"),
    Executable("joy", "game_controller_node", "ar4sim.nodes.joy.node:game_controller_main",
               description="a gamepad on joy (sensor_msgs/Joy) in SDL's GameController order"),
    Executable("foxglove_bridge", "foxglove_bridge", "ar4sim.nodes.foxglove_bridge.node:main",
               description="serve the graph to the Foxglove app over WebSocket (port 8765)"),
    Executable("annin_ar4_joystick_servo", "joystick_servo.py",
               "ar4sim.nodes.annin_ar4_joystick_servo.joystick_servo:main",
               description="a gamepad's /joy drives one arm at a time through servo_node"),
    Executable("annin_ar4_driver", "twin_follower",
               "ar4sim.nodes.annin_ar4_driver.twin_follower:main",
               description="a simulated AR4 twin follows the real arm's measured joint states"),
)


def default_registry() -> ExecutableRegistry:
    """Return a registry holding every executable ar4sim ships."""
    return ExecutableRegistry(BUILTIN)
