<?xml version="1.0"?>
<package format="3">
  <name>ros_gz_sim</name>
  <version>0.1.0</version>
  <description>The world server of ar4sim, started the way ros_gz_sim starts Gazebo.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
