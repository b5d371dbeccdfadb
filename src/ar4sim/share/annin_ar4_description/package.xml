<?xml version="1.0"?>
<package format="3">
  <name>annin_ar4_description</name>
  <version>0.1.0</version>
  <description>URDF description (xacro) of the Annin AR4 arm and its gripper, models mk1 to mk3.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>xacro</exec_depend>
  <exec_depend>annin_ar4_driver</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
