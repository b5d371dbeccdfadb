<?xml version="1.0"?>
<package format="3">
  <name>ros_gz_bridge</name>
  <version>0.1.0</version>
  <description>The parameter_bridge of ar4sim: takes the TOPIC@ROS_TYPE[GZ_TYPE specs of ros_gz_bridge and checks each against what the simulated world publishes itself, such as /clock; a spec the world has no counterpart for is named and skipped.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <!-- The dependencies ROS 2's ros_gz_bridge declares for running (depend);
       ar4sim's Python stand-in needs none of them installed. -->
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>ament_cmake_python</buildtool_depend>
  <buildtool_depend>pkg-config</buildtool_depend>
  <buildtool_depend>rosidl_pycommon</buildtool_depend>
  <exec_depend>actuator_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>gps_msgs</exec_depend>
  <exec_depend>gz_msgs_vendor</exec_depend>
  <exec_depend>gz_transport_vendor</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rclcpp</exec_depend>
  <exec_depend>rclcpp_components</exec_depend>
  <exec_depend>ros_gz_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>vision_msgs</exec_depend>
  <exec_depend>yaml_cpp_vendor</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
