<?xml version="1.0"?>
<!-- A small camera on the AR4's tool flange, beside the gripper, looking where the gripper
     points (link_6's +z). Two frames: wrist_camera_link (x forward, the way Gazebo's camera
     looks) and wrist_camera_optical_frame (z forward, x right, y down: the frame its images are
     stamped in, as ROS cameras are). The <gazebo> block is the camera sensor (ros_gz style):
     640x480 RGB at 30 Hz on <namespace>/wrist_camera/image_raw and .../camera_info. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="ar_wrist_camera" params="tf_prefix parent namespace">
    <link name="${tf_prefix}wrist_camera_link"/>
    <link name="${tf_prefix}wrist_camera_optical_frame"/>

    <!-- 5 cm off the flange's axis, 2 cm up from it, turned so that x runs along parent's +z. -->
    <joint name="${tf_prefix}wrist_camera_joint" type="fixed">
      <origin xyz="0 0.05 0.02" rpy="0 ${-pi/2} 0"/>
      <parent link="${tf_prefix}${parent}"/>
      <child link="${tf_prefix}wrist_camera_link"/>
    </joint>
    <joint name="${tf_prefix}wrist_camera_optical_joint" type="fixed">
      <origin xyz="0 0 0" rpy="${-pi/2} 0 ${-pi/2}"/>
      <parent link="${tf_prefix}wrist_camera_link"/>
      <child link="${tf_prefix}wrist_camera_optical_frame"/>
    </joint>

    <gazebo reference="${tf_prefix}wrist_camera_link">
      <sensor name="wrist_camera" type="camera">
        <camera>
          <horizontal_fov>1.2</horizontal_fov>
          <image><width>640</width><height>480</height><format>R8G8B8</format></image>
          <clip><near>0.02</near><far>10</far></clip>
        </camera>
        <always_on>true</always_on>
        <update_rate>30</update_rate>
        <topic>${namespace}/wrist_camera/image_raw</topic>
        <gz_frame_id>${tf_prefix}wrist_camera_optical_frame</gz_frame_id>
      </sensor>
    </gazebo>
  </xacro:macro>
</robot>
