<?xml version="1.0"?>
<package format="3">
  <name>controller_manager</name>
  <version>0.1.0</version>
  <description>The controller_manager executables of ar4sim: spawner loads, configures and activates controllers on a running controller manager; ros2_control_node runs a controller manager on the wall clock (in a simulated world the world server runs one per robot on simulated time). Both take the command lines of ROS 2's controller_manager.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <!-- The dependencies ROS 2's controller_manager declares for running (depend, exec_depend);
       ar4sim's Python stand-in needs none of them installed. -->
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>ament_cmake_python</buildtool_depend>
  <exec_depend>controller_interface</exec_depend>
  <exec_depend>controller_manager_msgs</exec_depend>
  <exec_depend>hardware_interface</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>pluginlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rclcpp</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>realtime_tools</exec_depend>
  <exec_depend>ros2param</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
