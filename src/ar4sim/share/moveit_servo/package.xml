<?xml version="1.0"?>
<package format="3">
  <name>moveit_servo</name>
  <version>0.1.0</version>
  <description>The servo_node of ar4sim: real-time jogging of one arm from twist, joint jog or pose commands, with singularity, joint-limit and collision scaling, as MoveIt Servo does.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <!-- What MoveIt's moveit_servo declares for running; ar4sim's Python stand-in needs none installed. -->
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>moveit_core</exec_depend>
  <exec_depend>moveit_msgs</exec_depend>
  <exec_depend>moveit_ros_planning</exec_depend>
  <exec_depend>control_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
