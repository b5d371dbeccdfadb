<?xml version="1.0"?>
<package format="3">
  <name>annin_ar4_joystick_servo</name>
  <version>0.1.0</version>
  <description>Xbox teleoperation of the AR4 through MoveIt Servo: joy_node, the joystick_servo.py mapping node, its servo config and launch file.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>annin_ar4_description</exec_depend>
  <exec_depend>annin_ar4_moveit_config</exec_depend>
  <exec_depend>control_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>joy</exec_depend>
  <exec_depend>launch_param_builder</exec_depend>
  <exec_depend>moveit_msgs</exec_depend>
  <exec_depend>moveit_ros_move_group</exec_depend>
  <exec_depend>moveit_servo</exec_depend>
  <exec_depend>rviz2</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
