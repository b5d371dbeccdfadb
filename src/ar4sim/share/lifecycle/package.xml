<?xml version="1.0"?>
<package format="3">
  <name>lifecycle</name>
  <version>0.1.0</version>
  <description>The managed talker of ar4sim, as in ROS 2's lifecycle demo: once configured and activated it publishes 'Lifecycle HelloWorld #N' on lifecycle_chatter.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <!-- The dependencies ROS 2's lifecycle demo declares for running (exec_depend). -->
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>rclcpp_lifecycle</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
