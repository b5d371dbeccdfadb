<?xml version="1.0"?>
<package format="3">
  <name>joy</name>
  <version>0.1.0</version>
  <description>The joy_node and game_controller_node of ar4sim: read a gamepad through SDL2 and publish it on joy (sensor_msgs/msg/Joy), with rumble from joy/set_feedback, as ROS 2's joy 3.3.0 does.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <!-- What ROS 2's joy declares for running; ar4sim's Python stand-in needs none installed. -->
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>rclcpp</exec_depend>
  <exec_depend>rclcpp_components</exec_depend>
  <exec_depend>sdl2_vendor</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
