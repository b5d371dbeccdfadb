<?xml version="1.0"?>
<!-- Two AR4 arms, /left and /right, in one simulated world: the XML form of gazebo.launch.py. -->
<launch>
  <arg name="ar_model" default="mk3" description="Model of AR4">
    <choice value="mk1"/>
    <choice value="mk2"/>
    <choice value="mk3"/>
  </arg>
  <arg name="scene_camera" default="true"
    description="A camera that sees both arms (/scene_camera/image_raw)">
    <choice value="true"/>
    <choice value="false"/>
  </arg>
  <arg name="wrist_cameras" default="false"
    description="A camera on each arm's flange (/left/wrist_camera/image_raw, ...)">
    <choice value="true"/>
    <choice value="false"/>
  </arg>
  <let name="controllers" value="$(find-pkg-share annin_ar4_driver)/config/controllers.yaml"/>
  <!-- The scene camera is a sensor of the world file, so the argument picks the world. -->
  <include file="$(find-pkg-share ros_gz_sim)/launch/gz_sim.launch.py" if="$(var scene_camera)">
    <arg name="gz_args" value="-r -v 4 $(find-pkg-share annin_ar4_multi_arm)/worlds/dual_arm.world"/>
    <arg name="on_exit_shutdown" value="True"/>
  </include>
  <include file="$(find-pkg-share ros_gz_sim)/launch/gz_sim.launch.py" unless="$(var scene_camera)">
    <arg name="gz_args" value="-r -v 4 $(find-pkg-share annin_ar4_gazebo)/worlds/empty.world"/>
    <arg name="on_exit_shutdown" value="True"/>
  </include>

  <group>
    <push_ros_namespace namespace="left"/>
    <node pkg="robot_state_publisher" exec="robot_state_publisher" output="both">
      <param name="robot_description" value="$(command '$(find-exec xacro) $(find-pkg-share annin_ar4_description)/urdf/ar_gazebo.urdf.xacro ar_model:=$(var ar_model) namespace:=/left wrist_camera:=$(var wrist_cameras) simulation_controllers:=$(var controllers)')"/>
      <param name="use_sim_time" value="true"/>
      <remap from="/tf" to="tf"/>
      <remap from="/tf_static" to="tf_static"/>
    </node>
    <node pkg="controller_manager" exec="spawner" args="joint_state_broadcaster -c /left/controller_manager"/>
    <node pkg="ros_gz_sim" exec="create" output="screen" args="-name /left_arm -topic /left/robot_description -x -0.5 -y 0 -z 0"/>
  </group>
  <!-- As in gazebo.launch.py, these two spawners sit outside the arm's namespace. -->
  <node pkg="controller_manager" exec="spawner" args="joint_trajectory_controller --param-file $(var controllers) -c /left/controller_manager"/>
  <node pkg="controller_manager" exec="spawner" args="gripper_controller --param-file $(var controllers) -c /left/controller_manager"/>

  <group>
    <push_ros_namespace namespace="right"/>
    <node pkg="robot_state_publisher" exec="robot_state_publisher" output="both">
      <param name="robot_description" value="$(command '$(find-exec xacro) $(find-pkg-share annin_ar4_description)/urdf/ar_gazebo.urdf.xacro ar_model:=$(var ar_model) namespace:=/right wrist_camera:=$(var wrist_cameras) simulation_controllers:=$(var controllers)')"/>
      <param name="use_sim_time" value="true"/>
      <remap from="/tf" to="tf"/>
      <remap from="/tf_static" to="tf_static"/>
    </node>
    <node pkg="controller_manager" exec="spawner" args="joint_state_broadcaster -c /right/controller_manager"/>
    <node pkg="ros_gz_sim" exec="create" output="screen" args="-name /right_arm -topic /right/robot_description -x 0.5 -y 0 -z 0"/>
  </group>
  <!-- As in gazebo.launch.py, these two spawners sit outside the arm's namespace. -->
  <node pkg="controller_manager" exec="spawner" args="joint_trajectory_controller --param-file $(var controllers) -c /right/controller_manager"/>
  <node pkg="controller_manager" exec="spawner" args="gripper_controller --param-file $(var controllers) -c /right/controller_manager"/>

  <node pkg="ros_gz_bridge" exec="parameter_bridge" output="screen" args="/clock@rosgraph_msgs/msg/Clock[ignition.msgs.Clock"/>
</launch>
