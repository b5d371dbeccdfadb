<?xml version="1.0"?>
<!-- The ros2_control system of the AR4 arm: six joints commanded in position and velocity. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <xacro:macro name="ar_ros2_control_joint" params="tf_prefix name limits offsets">
    <joint name="${tf_prefix}${name}">
      <command_interface name="position">
        <param name="min">${limits[name].min}</param>
        <param name="max">${limits[name].max}</param>
      </command_interface>
      <command_interface name="velocity"/>
      <state_interface name="position">
        <param name="initial_value">0.0</param>
      </state_interface>
      <state_interface name="velocity">
        <param name="initial_value">0.0</param>
      </state_interface>
      <param name="position_offset">${offsets[name]}</param>
    </joint>
  </xacro:macro>

  <xacro:macro name="ar_ros2_control" params="name plugin_name serial_port calibrate tf_prefix ar_model">
    <xacro:property name="config"
      value="${xacro.load_yaml('$(find annin_ar4_description)/config/' + ar_model + '.yaml')}"/>
    <xacro:property name="offsets"
      value="${xacro.load_yaml('$(find annin_ar4_driver)/config/joint_offsets/' + ar_model + '.yaml')}"/>
    <xacro:property name="driver"
      value="${xacro.load_yaml('$(find annin_ar4_driver)/config/driver.yaml')}"/>
    <ros2_control name="${name}" type="system">
      <hardware>
        <plugin>${plugin_name}</plugin>
        <param name="ar_model">${ar_model}</param>
        <param name="serial_port">${serial_port}</param>
        <param name="calibrate">${calibrate}</param>
        <param name="calib_sequence">${driver.calib_sequence}</param>
        <param name="velocity_control_enabled">${driver.velocity_control_enabled}</param>
        <param name="tf_prefix">${tf_prefix}</param>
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
  </xacro:macro>
</robot>
