<?xml version="1.0"?>
<!-- Semantic description of one AR4 arm with (unless include_gripper:=false) its gripper.
     Arguments: name (required, the robot name of the URDF: mk1, mk2 or mk3),
     tf_prefix (""), include_gripper (true). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="$(arg name)">
  <xacro:arg name="tf_prefix" default=""/>
  <xacro:arg name="include_gripper" default="true"/>

  <xacro:include filename="$(find annin_ar4_moveit_config)/srdf/ar_macro.srdf.xacro"/>
  <xacro:include filename="$(find annin_ar4_moveit_config)/srdf/ar_gripper_macro.srdf.xacro"/>

  <xacro:ar_srdf tf_prefix="$(arg tf_prefix)"/>
  <xacro:if value="$(arg include_gripper)">
    <xacro:ar_gripper_srdf tf_prefix="$(arg tf_prefix)"/>
  </xacro:if>
</robot>
