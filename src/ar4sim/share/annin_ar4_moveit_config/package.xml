<?xml version="1.0"?>
<package format="3">
  <name>annin_ar4_moveit_config</name>
  <version>0.1.0</version>
  <description>Planning configuration of the Annin AR4 arm: semantic description, limits, kinematics, controllers.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>annin_ar4_description</exec_depend>
  <exec_depend>moveit_ros_move_group</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
