<?xml version="1.0"?>
<!-- The ros2_control system of the AR4 gripper: jaw1 commanded in position, jaw2 its mimic. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <xacro:macro name="ar_gripper_ros2_control" params="name plugin_name serial_port tf_prefix">
    <xacro:property name="gripper_driver"
      value="${xacro.load_yaml('$(find annin_ar4_driver)/config/gripper_driver.yaml')}"/>
    <ros2_control name="${name}" type="system">
      <hardware>
        <plugin>${plugin_name}</plugin>
        <param name="serial_port">${serial_port}</param>
        <param name="use_overcurrent_protection">${gripper_driver.use_overcurrent_protection}</param>
        <param name="ACS712_version_current">${gripper_driver.ACS712_version_current}</param>
        <param name="closed_servo_angle">${gripper_driver.closed_servo_angle}</param>
        <param name="open_servo_angle">${gripper_driver.open_servo_angle}</param>
        <param name="tf_prefix">${tf_prefix}</param>
      </hardware>
      <joint name="${tf_prefix}gripper_jaw1_joint">
        <command_interface name="position"/>
        <state_interface name="position"/>
        <state_interface name="velocity"/>
      </joint>
      <joint name="${tf_prefix}gripper_jaw2_joint">
        <param name="mimic">${tf_prefix}gripper_jaw1_joint</param>
        <param name="multiplier">1</param>
        <state_interface name="position"/>
        <state_interface name="velocity"/>
      </joint>
    </ros2_control>
  </xacro:macro>
</robot>
