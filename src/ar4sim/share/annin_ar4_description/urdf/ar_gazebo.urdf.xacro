<?xml version="1.0"?>
<!-- One AR4 arm with its gripper in simulation: Gazebo's ros2_control systems and the plugin that
     runs the controller manager under `namespace` with the controllers file given.
     Arguments: ar_model (required: mk1, mk2 or mk3), simulation_controllers (path of the
     controllers YAML), tf_prefix (""), namespace (""), mesh_dir ("" draws primitives),
     mesh_format, wrist_camera (false; true adds a camera on the tool flange, see
     ar_wrist_camera_macro.xacro). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="$(arg ar_model)">
  <xacro:arg name="tf_prefix" default=""/>
  <xacro:arg name="namespace" default=""/>
  <xacro:arg name="simulation_controllers" default=""/>
  <xacro:arg name="mesh_dir" default=""/>
  <xacro:arg name="mesh_format" default="stl"/>
  <xacro:arg name="wrist_camera" default="false"/>

  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_macro.xacro"/>
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_gripper_macro.xacro"/>
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar.ros2_control.xacro"/>
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_gripper.ros2_control.xacro"/>
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_wrist_camera_macro.xacro"/>

  <link name="world"/>

  <xacro:ar_robot ar_model="$(arg ar_model)" tf_prefix="$(arg tf_prefix)" parent="world"
    mesh_dir="$(arg mesh_dir)" mesh_format="$(arg mesh_format)">
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </xacro:ar_robot>
  <xacro:ar_gripper tf_prefix="$(arg tf_prefix)" parent="$(arg tf_prefix)ee_link"
    mesh_dir="$(arg mesh_dir)" mesh_format="$(arg mesh_format)"/>
  <xacro:if value="$(arg wrist_camera)">
    <xacro:ar_wrist_camera tf_prefix="$(arg tf_prefix)" parent="link_6"
      namespace="$(arg namespace)"/>
  </xacro:if>

  <xacro:ar_ros2_control name="$(arg ar_model)" plugin_name="gz_ros2_control/GazeboSimSystem"
    serial_port="" calibrate="False" tf_prefix="$(arg tf_prefix)" ar_model="$(arg ar_model)"/>
  <xacro:ar_gripper_ros2_control name="ARGripperGazeboSystem"
    plugin_name="gz_ros2_control/GazeboSimSystem" serial_port="" tf_prefix="$(arg tf_prefix)"/>

  <gazebo>
    <plugin filename="libgz_ros2_control-system"
      name="gz_ros2_control::GazeboSimROS2ControlPlugin">
      <parameters>$(arg simulation_controllers)</parameters>
      <ros>
        <namespace>$(arg namespace)</namespace>
      </ros>
    </plugin>
  </gazebo>
</robot>
