<?xml version="1.0"?>
<package format="3">
  <name>annin_ar4_driver</name>
  <version>0.1.0</version>
  <description>Driver of the real Annin AR4 arm: ros2_control hardware interfaces for its Teensy and Nano boards, driver.launch.py, controllers, calibration offsets, board settings.</description>
  <maintainer email="ar4sim@example.com">ar4sim</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <exec_depend>controller_manager</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>xacro</exec_depend>
  <exec_depend>joint_state_broadcaster</exec_depend>
  <exec_depend>joint_trajectory_controller</exec_depend>
  <exec_depend>position_controllers</exec_depend>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
