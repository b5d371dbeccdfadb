<?xml version="1.0"?>
<package format="3">
  <name>annin_ar4_multi_arm</name>
  <version>0.1.0</version>
  <description>Two Annin AR4 arms, /left and /right, in one simulated world.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>annin_ar4_description</exec_depend>
  <exec_depend>annin_ar4_driver</exec_depend>
  <exec_depend>annin_ar4_gazebo</exec_depend>
  <exec_depend>controller_manager</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>ros_gz_bridge</exec_depend>
  <exec_depend>ros_gz_sim</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
