<?xml version="1.0"?>
<package format="3">
  <name>foxglove_bridge</name>
  <version>0.1.0</version>
  <description>The foxglove_bridge of ar4sim: serve the graph's topics (CDR, ros2msg schemas) to the Foxglove app over the Foxglove WebSocket protocol, through the foxglove-sdk package, with foxglove_bridge's parameter names.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <!-- What ROS 2's foxglove_bridge declares for running; ar4sim's Python stand-in needs none installed. -->
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>ament_index_cpp</exec_depend>
  <exec_depend>rclcpp</exec_depend>
  <exec_depend>rclcpp_components</exec_depend>
  <exec_depend>resource_retriever</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
