<?xml version="1.0"?>
<!-- One AR4 arm (and its servo gripper unless include_gripper:=False) on the real boards: the
     Teensy through annin_ar4_driver/ARHardwareInterface, the Nano through
     annin_ar4_driver/ARServoGripperHWInterface. driver.launch.py renders this file.
     Arguments: ar_model (required: mk1, mk2 or mk3), serial_port, calibrate (True/False),
     tf_prefix, include_gripper, arduino_serial_port, as upstream; and ar4sim's guard settings:
     guard ("on", or exactly "off-i-accept-the-risk"), assume_calibrated ("no", or exactly
     "yes-calibrated-since-power-on"), guard_watchdog_s. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="$(arg ar_model)">
  <xacro:arg name="tf_prefix" default=""/>
  <xacro:arg name="include_gripper" default="True"/>
  <xacro:arg name="serial_port" default="/dev/ttyACM0"/>
  <xacro:arg name="arduino_serial_port" default="/dev/ttyUSB0"/>
  <xacro:arg name="calibrate" default="True"/>
  <xacro:arg name="guard" default="on"/>
  <xacro:arg name="assume_calibrated" default="no"/>
  <xacro:arg name="guard_watchdog_s" default="0.2"/>

  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_macro.xacro"/>
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_gripper_macro.xacro"/>
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar.ros2_control.xacro"/>
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_gripper.ros2_control.xacro"/>

  <xacro:property name="ar_model" value="$(arg ar_model)"/>
  <xacro:property name="tf_prefix" value="$(arg tf_prefix)"/>
  <xacro:property name="config"
    value="${xacro.load_yaml('$(find annin_ar4_description)/config/' + ar_model + '.yaml')}"/>
  <xacro:property name="offsets"
    value="${xacro.load_yaml('$(find annin_ar4_driver)/config/joint_offsets/' + ar_model + '.yaml')}"/>
  <xacro:property name="driver"
    value="${xacro.load_yaml('$(find annin_ar4_driver)/config/driver.yaml')}"/>

  <link name="world"/>

  <xacro:ar_robot ar_model="${ar_model}" tf_prefix="${tf_prefix}" parent="world"
    mesh_dir="" mesh_format="stl">
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </xacro:ar_robot>

  <!-- The component is named after the model, as upstream names it (reset_estop.sh <model>). -->
  <ros2_control name="${ar_model}" type="system">
    <hardware>
      <plugin>annin_ar4_driver/ARHardwareInterface</plugin>
      <param name="ar_model">${ar_model}</param>
      <param name="serial_port">$(arg serial_port)</param>
      <param name="calibrate">$(arg calibrate)</param>
      <param name="calib_sequence">${driver.calib_sequence}</param>
      <param name="velocity_control_enabled">${driver.velocity_control_enabled}</param>
      <param name="tf_prefix">${tf_prefix}</param>
      <param name="guard">$(arg guard)</param>
      <param name="assume_calibrated">$(arg assume_calibrated)</param>
      <param name="guard_watchdog_s">$(arg guard_watchdog_s)</param>
    </hardware>
    <xacro:ar_ros2_control_joint tf_prefix="${tf_prefix}"
      name="joint_1" limits="${config.joint_limits}" offsets="${offsets}"/>
    <xacro:ar_ros2_control_joint tf_prefix="${tf_prefix}"
      name="joint_2" limits="${config.joint_limits}" offsets="${offsets}"/>
    <xacro:ar_ros2_control_joint tf_prefix="${tf_prefix}"
      name="joint_3" limits="${config.joint_limits}" offsets="${offsets}"/>
    <xacro:ar_ros2_control_joint tf_prefix="${tf_prefix}"
      name="joint_4" limits="${config.joint_limits}" offsets="${offsets}"/>
    <xacro:ar_ros2_control_joint tf_prefix="${tf_prefix}"
      name="joint_5" limits="${config.joint_limits}" offsets="${offsets}"/>
    <xacro:ar_ros2_control_joint tf_prefix="${tf_prefix}"
      name="joint_6" limits="${config.joint_limits}" offsets="${offsets}"/>
  </ros2_control>

  <xacro:if value="$(arg include_gripper)">
    <xacro:ar_gripper tf_prefix="${tf_prefix}" parent="${tf_prefix}ee_link"
      mesh_dir="" mesh_format="stl"/>
    <xacro:ar_gripper_ros2_control name="ar_servo_gripper"
      plugin_name="annin_ar4_driver/ARServoGripperHWInterface"
      serial_port="$(arg arduino_serial_port)" tf_prefix="${tf_prefix}"/>
  </xacro:if>
</robot>
