<?xml version="1.0"?>
<package format="3">
  <name>robot_state_publisher</name>
  <version>0.1.0</version>
  <description>The robot_state_publisher of ar4sim: takes a URDF from its robot_description parameter and publishes the poses of the robot's links on tf (from its joint states) and tf_static, and the description itself on robot_description.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <!-- The dependencies ROS 2's robot_state_publisher declares for running (depend);
       ar4sim's Python stand-in needs none of them installed. -->
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>kdl_parser</exec_depend>
  <exec_depend>orocos_kdl_vendor</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rclcpp</exec_depend>
  <exec_depend>rclcpp_components</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>urdf</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
