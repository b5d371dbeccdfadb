<?xml version="1.0"?>
<!-- One AR4 arm (and its gripper unless include_gripper:=false) on the real hardware drivers.
     Arguments: ar_model (required: mk1, mk2 or mk3), tf_prefix (""), include_gripper (true),
     serial_port, arduino_serial_port, calibrate, mesh_dir ("" draws primitives), mesh_format. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="$(arg ar_model)">
  <xacro:arg name="tf_prefix" default=""/>
  <xacro:arg name="include_gripper" default="true"/>
  <xacro:arg name="serial_port" default="/dev/ttyACM0"/>
  <xacro:arg name="arduino_serial_port" default="/dev/ttyUSB0"/>
  <xacro:arg name="calibrate" default="True"/>
  <xacro:arg name="mesh_dir" default=""/>
  <xacro:arg name="mesh_format" default="stl"/>

  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_macro.xacro"/>
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_gripper_macro.xacro"/>
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar.ros2_control.xacro"/>
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_gripper.ros2_control.xacro"/>

  <link name="world"/>

  <xacro:ar_robot ar_model="$(arg ar_model)" tf_prefix="$(arg tf_prefix)" parent="world"
    mesh_dir="$(arg mesh_dir)" mesh_format="$(arg mesh_format)">
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </xacro:ar_robot>

  <xacro:ar_ros2_control name="$(arg ar_model)" plugin_name="annin_ar4_driver/ARHardwareInterface"
    serial_port="$(arg serial_port)" calibrate="$(arg calibrate)" tf_prefix="$(arg tf_prefix)"
    ar_model="$(arg ar_model)"/>

  <xacro:if value="$(arg include_gripper)">
    <xacro:ar_gripper tf_prefix="$(arg tf_prefix)" parent="$(arg tf_prefix)ee_link"
      mesh_dir="$(arg mesh_dir)" mesh_format="$(arg mesh_format)"/>
    <xacro:ar_gripper_ros2_control name="ar_servo_gripper"
      plugin_name="annin_ar4_driver/ARServoGripperHWInterface"
      serial_port="$(arg arduino_serial_port)" tf_prefix="$(arg tf_prefix)"/>
  </xacro:if>
</robot>
