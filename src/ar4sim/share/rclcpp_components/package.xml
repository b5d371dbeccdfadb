<?xml version="1.0"?>
<package format="3">
  <name>rclcpp_components</name>
  <version>0.1.0</version>
  <description>ar4sim's component container: it answers composition_interfaces' LoadNode, UnloadNode and ListNodes and loads ar4sim's registered executables as composable nodes, in one process on one graph.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <exec_depend>composition_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
