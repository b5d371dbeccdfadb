<?xml version="1.0"?>
<!-- The AR4 servo gripper: a base on the tool flange and two jaws that slide towards each other.
     gripper_jaw2_joint mimics gripper_jaw1_joint; its frame is turned half a turn about y, so the
     same stroke moves it the other way. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- the shape and inertial macros -->
  <xacro:include filename="$(find annin_ar4_description)/urdf/ar_macro.xacro"/>

  <xacro:property name="ar_gripper_stroke" value="0.014"/>

  <!-- One jaw: a finger plate reaching out past the base along -y of the jaw frame. -->
  <xacro:macro name="ar_gripper_jaw_geometry" params="name mesh_dir mesh_format">
    <xacro:if value="${mesh_dir == ''}">
      <xacro:ar_block x="-0.004" y="-0.014" z="0" sx="0.008" sy="0.032" sz="0.016"/>
    </xacro:if>
    <xacro:unless value="${mesh_dir == ''}">
      <xacro:ar_user_mesh name="${name}" mesh_dir="${mesh_dir}" mesh_format="${mesh_format}"/>
    </xacro:unless>
  </xacro:macro>

  <xacro:macro name="ar_gripper" params="tf_prefix parent mesh_dir:='' mesh_format:=stl">
    <joint name="${tf_prefix}gripper_base_joint" type="fixed">
      <origin xyz="0 0 0" rpy="-1.5708 0 0"/>
      <parent link="${parent}"/>
      <child link="${tf_prefix}gripper_base_link"/>
    </joint>

    <link name="${tf_prefix}gripper_base_link">
      <xacro:ar_inertial xyz="-0.00073621 -0.02341392 -0.00435302" mass="0.08"
        ixx="2.375e-05" ixy="2e-08" ixz="-1.7e-07" iyy="4.082e-05" iyz="-2.9e-07"
        izz="4.254e-05"/>
      <xacro:if value="${mesh_dir == ''}">
        <!-- servo housing and the rail the jaws run on -->
        <xacro:ar_block x="0" y="-0.017" z="-0.004" sx="0.05" sy="0.03" sz="0.032"/>
        <xacro:ar_block x="0" y="-0.034" z="0.0" sx="0.07" sy="0.004" sz="0.012"/>
      </xacro:if>
      <xacro:unless value="${mesh_dir == ''}">
        <xacro:ar_user_mesh name="gripper_base_link" mesh_dir="${mesh_dir}"
          mesh_format="${mesh_format}"/>
      </xacro:unless>
    </link>

    <link name="${tf_prefix}gripper_jaw1_link">
      <xacro:ar_inertial xyz="-0.00435839 -0.00469536 0.00757141" mass="0.01"
        ixx="1.23e-06" ixy="-4e-08" ixz="1.2e-07" iyy="1.15e-06" iyz="1.6e-07" izz="1.02e-06"/>
      <xacro:ar_gripper_jaw_geometry name="gripper_jaw1_link" mesh_dir="${mesh_dir}"
        mesh_format="${mesh_format}"/>
    </link>

    <link name="${tf_prefix}gripper_jaw2_link">
      <xacro:ar_inertial xyz="-0.00423971 -0.00491236 0.00814582" mass="0.01"
        ixx="1.18e-06" ixy="-4e-08" ixz="1.3e-07" iyy="1.1e-06" iyz="1.3e-07" izz="1.01e-06"/>
      <xacro:ar_gripper_jaw_geometry name="gripper_jaw2_link" mesh_dir="${mesh_dir}"
        mesh_format="${mesh_format}"/>
    </link>

    <joint name="${tf_prefix}gripper_jaw1_joint" type="prismatic">
      <origin xyz="0 -0.036 0" rpy="0 0 0"/>
      <parent link="${tf_prefix}gripper_base_link"/>
      <child link="${tf_prefix}gripper_jaw1_link"/>
      <axis xyz="-1 0 0"/>
      <limit lower="0" upper="${ar_gripper_stroke}" effort="-1" velocity="1.0"/>
    </joint>

    <joint name="${tf_prefix}gripper_jaw2_joint" type="prismatic">
      <origin xyz="0 -0.036 0" rpy="0 ${-pi} 0"/>
      <parent link="${tf_prefix}gripper_base_link"/>
      <child link="${tf_prefix}gripper_jaw2_link"/>
      <axis xyz="-1 0 0"/>
      <limit lower="0" upper="${ar_gripper_stroke}" effort="1000" velocity="1.0"/>
      <mimic joint="${tf_prefix}gripper_jaw1_joint" multiplier="1" offset="0"/>
    </joint>
  </xacro:macro>
</robot>
