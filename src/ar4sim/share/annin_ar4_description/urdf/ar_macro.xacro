<?xml version="1.0"?>
<!-- The AR4 arm: base_link, link_1 ... link_6 and ee_link, for models mk1, mk2 and mk3.
     Geometry is drawn from primitives unless mesh_dir names a folder of the user's own meshes
     (one file per link, named like the unprefixed link, e.g. link_1.stl). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <xacro:property name="ar_valid_models" value="${['mk1', 'mk2', 'mk3']}"/>
  <xacro:property name="ar_velocity_limit" value="1.0472"/>
  <xacro:property name="ar_yellow" value="1 1 0 1"/>

  <!-- A cylinder from point (ax ay az) to point (bx by bz) of the link frame, with `trim` metres
       left off each end of the collision copy so that neighbouring links do not touch. -->
  <xacro:macro name="ar_rod" params="ax ay az bx by bz radius trim:=0">
    <xacro:property name="dx" value="${bx - ax}"/>
    <xacro:property name="dy" value="${by - ay}"/>
    <xacro:property name="dz" value="${bz - az}"/>
    <xacro:property name="length" value="${sqrt(dx * dx + dy * dy + dz * dz)}"/>
    <xacro:property name="rod_rpy" value="0 ${atan2(sqrt(dx * dx + dy * dy), dz)} ${atan2(dy, dx)}"/>
    <xacro:property name="rod_xyz" value="${(ax + bx) / 2} ${(ay + by) / 2} ${(az + bz) / 2}"/>
    <visual>
      <origin xyz="${rod_xyz}" rpy="${rod_rpy}"/>
      <geometry><cylinder radius="${radius}" length="${length}"/></geometry>
      <material name="ar_yellow"><color rgba="${ar_yellow}"/></material>
    </visual>
    <xacro:if value="${length - 2 * trim > 0.001}">
      <collision>
        <origin xyz="${rod_xyz}" rpy="${rod_rpy}"/>
        <geometry><cylinder radius="${radius}" length="${length - 2 * trim}"/></geometry>
      </collision>
    </xacro:if>
  </xacro:macro>

  <!-- A box of size (sx sy sz) centred at (x y z) of the link frame, drawn and colliding alike. -->
  <xacro:macro name="ar_block" params="x y z sx sy sz">
    <visual>
      <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
      <geometry><box size="${sx} ${sy} ${sz}"/></geometry>
      <material name="ar_yellow"><color rgba="${ar_yellow}"/></material>
    </visual>
    <collision>
      <origin xyz="${x} ${y} ${z}" rpy="0 0 0"/>
      <geometry><box size="${sx} ${sy} ${sz}"/></geometry>
    </collision>
  </xacro:macro>

  <!-- The user's mesh for link `name`, used for both drawing and collision. -->
  <xacro:macro name="ar_user_mesh" params="name mesh_dir mesh_format">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="file://${mesh_dir}/${name}.${mesh_format}"/></geometry>
      <material name="ar_yellow"><color rgba="${ar_yellow}"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="file://${mesh_dir}/${name}.${mesh_format}"/></geometry>
    </collision>
  </xacro:macro>

  <xacro:macro name="ar_inertial" params="xyz mass ixx ixy ixz iyy iyz izz">
    <inertial>
      <origin xyz="${xyz}" rpy="0 0 0"/>
      <mass value="${mass}"/>
      <inertia ixx="${ixx}" ixy="${ixy}" ixz="${ixz}" iyy="${iyy}" iyz="${iyz}" izz="${izz}"/>
    </inertial>
  </xacro:macro>

  <!-- A revolute arm joint with the limits of the model's configuration. -->
  <xacro:macro name="ar_arm_joint" params="tf_prefix name parent child xyz rpy axis limits">
    <joint name="${tf_prefix}${name}" type="revolute">
      <origin xyz="${xyz}" rpy="${rpy}"/>
      <parent link="${tf_prefix}${parent}"/>
      <child link="${tf_prefix}${child}"/>
      <axis xyz="${axis}"/>
      <limit lower="${limits[name].min}" upper="${limits[name].max}"
             effort="-1" velocity="${ar_velocity_limit}"/>
    </joint>
  </xacro:macro>

  <!-- The arm, attached to `parent` (never prefixed) at the <origin> block given. -->
  <xacro:macro name="ar_robot" params="ar_model tf_prefix parent *origin mesh_dir:='' mesh_format:=stl">
    <xacro:if value="${ar_model not in ar_valid_models}">
      <xacro:property name="ar_model_error" lazy_eval="false"
        value="${xacro.fatal('unknown ar_model \'' + str(ar_model) + '\' (valid models: ' + ', '.join(ar_valid_models) + ')')}"/>
    </xacro:if>
    <xacro:property name="config"
      value="${xacro.load_yaml('$(find annin_ar4_description)/config/' + ar_model + '.yaml')}"/>
    <xacro:property name="limits" value="${config.joint_limits}"/>
    <xacro:property name="l6" value="${config.l6_length}"/>
    <xacro:property name="primitives" value="${mesh_dir == ''}"/>

    <joint name="${tf_prefix}base_joint" type="fixed">
      <xacro:insert_block name="origin"/>
      <parent link="${parent}"/>
      <child link="${tf_prefix}base_link"/>
    </joint>

    <link name="${tf_prefix}base_link">
      <xacro:ar_inertial xyz="-4.6941e-06 0.054174 0.038824" mass="0.7102"
        ixx="0.0039943" ixy="3.697e-07" ixz="-5.7364e-08" iyy="0.0014946" iyz="-0.00036051"
        izz="0.0042554"/>
      <xacro:if value="${primitives}">
        <xacro:ar_block x="0" y="0.045" z="0.03" sx="0.13" sy="0.2" sz="0.06"/>
      </xacro:if>
      <xacro:unless value="${primitives}">
        <xacro:ar_user_mesh name="base_link" mesh_dir="${mesh_dir}" mesh_format="${mesh_format}"/>
      </xacro:unless>
    </link>

    <!-- link_1 hangs downwards in its own frame (joint_1 turns it over): a column up to the
         shoulder height, then an arm out to the shoulder axis. -->
    <link name="${tf_prefix}link_1">
      <xacro:ar_inertial xyz="-0.022706 0.04294 -0.12205" mass="0.88065"
        ixx="0.0034" ixy="0.00042296" ixz="-0.00089231" iyy="0.0041778" iyz="0.0010848"
        izz="0.0027077"/>
      <xacro:if value="${primitives}">
        <xacro:ar_rod ax="0" ay="0" az="-0.06" bx="0" by="0" bz="-0.16977" radius="0.05"/>
        <xacro:ar_rod ax="0" ay="0" az="-0.16977" bx="0" by="0.04" bz="-0.16977" radius="0.045"
          trim="0"/>
      </xacro:if>
      <xacro:unless value="${primitives}">
        <xacro:ar_user_mesh name="link_1" mesh_dir="${mesh_dir}" mesh_format="${mesh_format}"/>
      </xacro:unless>
    </link>

    <link name="${tf_prefix}link_2">
      <xacro:ar_inertial xyz="0.064818 -0.11189 -0.038671" mass="0.57738"
        ixx="0.0047312" ixy="0.0022624" ixz="0.00032144" iyy="0.0020836" iyz="-0.00056569"
        izz="0.0056129"/>
      <xacro:if value="${primitives}">
        <xacro:ar_rod ax="0" ay="0" az="0" bx="0" by="-0.305" bz="0.007" radius="0.035"
          trim="0.05"/>
        <xacro:ar_rod ax="0" ay="0" az="-0.03" bx="0" by="0" bz="0.03" radius="0.04"/>
      </xacro:if>
      <xacro:unless value="${primitives}">
        <xacro:ar_user_mesh name="link_2" mesh_dir="${mesh_dir}" mesh_format="${mesh_format}"/>
      </xacro:unless>
    </link>

    <!-- link_3 is the elbow housing: joint_4 sits at its origin. -->
    <link name="${tf_prefix}link_3">
      <xacro:ar_inertial xyz="-0.00029765 -0.023661 -0.0019125" mass="0.1787"
        ixx="0.0001685" ixy="-2.7713e-05" ixz="5.6885e-06" iyy="0.00012865" iyz="2.9256e-05"
        izz="0.00020744"/>
      <xacro:if value="${primitives}">
        <xacro:ar_rod ax="0" ay="0" az="-0.035" bx="0" by="0" bz="0.035" radius="0.038"
          trim="0.0"/>
      </xacro:if>
      <xacro:unless value="${primitives}">
        <xacro:ar_user_mesh name="link_3" mesh_dir="${mesh_dir}" mesh_format="${mesh_format}"/>
      </xacro:unless>
    </link>

    <link name="${tf_prefix}link_4">
      <xacro:ar_inertial xyz="-0.0016798 -0.00057319 -0.074404" mass="0.34936"
        ixx="0.0030532" ixy="-1.8615e-05" ixz="-7.0047e-05" iyy="0.0031033" iyz="-2.3301e-05"
        izz="0.00022264"/>
      <xacro:if value="${primitives}">
        <xacro:ar_rod ax="0" ay="0" az="0" bx="0" by="0" bz="-0.22263" radius="0.03"
          trim="0.05"/>
      </xacro:if>
      <xacro:unless value="${primitives}">
        <xacro:ar_user_mesh name="link_4" mesh_dir="${mesh_dir}" mesh_format="${mesh_format}"/>
      </xacro:unless>
    </link>

    <!-- link_5 is the wrist: a hub on the joint_5 axis (x) and a short neck up to joint_6. -->
    <link name="${tf_prefix}link_5">
      <xacro:ar_inertial xyz="0.0015066 -1.3102e-05 -0.012585" mass="0.11562"
        ixx="5.5035e-05" ixy="-1.019e-08" ixz="-2.6243e-06" iyy="8.2921e-05" iyz="1.4437e-08"
        izz="5.2518e-05"/>
      <xacro:if value="${primitives}">
        <xacro:ar_rod ax="-0.025" ay="0" az="0" bx="0.025" by="0" bz="0" radius="0.024"
          trim="0.0"/>
        <xacro:ar_rod ax="0" ay="0" az="0" bx="0" by="0" bz="${l6}" radius="0.018" trim="0.02"/>
      </xacro:if>
      <xacro:unless value="${primitives}">
        <xacro:ar_user_mesh name="link_5" mesh_dir="${mesh_dir}" mesh_format="${mesh_format}"/>
      </xacro:unless>
    </link>

    <!-- link_6 is the tool flange. -->
    <link name="${tf_prefix}link_6">
      <xacro:ar_inertial xyz="2.9287e-10 -1.6472e-09 0.0091432" mass="0.013863"
        ixx="1.3596e-06" ixy="3.0585e-13" ixz="5.7102e-14" iyy="1.7157e-06" iyz="6.3369e-09"
        izz="2.4332e-06"/>
      <xacro:if value="${primitives}">
        <xacro:ar_rod ax="0" ay="0" az="-0.008" bx="0" by="0" bz="0" radius="0.022"/>
      </xacro:if>
      <xacro:unless value="${primitives}">
        <xacro:ar_user_mesh name="link_6" mesh_dir="${mesh_dir}" mesh_format="${mesh_format}"/>
      </xacro:unless>
    </link>

    <link name="${tf_prefix}ee_link"/>

    <xacro:ar_arm_joint tf_prefix="${tf_prefix}" name="joint_1" parent="base_link"
      child="link_1" xyz="0 0 0" rpy="${pi} 0 0" axis="0 0 1" limits="${limits}"/>
    <xacro:ar_arm_joint tf_prefix="${tf_prefix}" name="joint_2" parent="link_1"
      child="link_2" xyz="0 0.0642 -0.16977" rpy="1.5708 0 -1.5708" axis="0 0 -1"
      limits="${limits}"/>
    <xacro:ar_arm_joint tf_prefix="${tf_prefix}" name="joint_3" parent="link_2"
      child="link_3" xyz="0 -0.305 0.007" rpy="0 0 3.1416" axis="0 0 -1" limits="${limits}"/>
    <xacro:ar_arm_joint tf_prefix="${tf_prefix}" name="joint_4" parent="link_3"
      child="link_4" xyz="0 0 0" rpy="1.5708 0 -1.5708" axis="0 0 -1" limits="${limits}"/>
    <xacro:ar_arm_joint tf_prefix="${tf_prefix}" name="joint_5" parent="link_4"
      child="link_5" xyz="0 0 -0.22263" rpy="${pi} 0 -1.5708" axis="1 0 0" limits="${limits}"/>
    <xacro:ar_arm_joint tf_prefix="${tf_prefix}" name="joint_6" parent="link_5"
      child="link_6" xyz="0 0 ${l6}" rpy="0 0 3.1416" axis="0 0 1" limits="${limits}"/>

    <joint name="${tf_prefix}ee_joint" type="fixed">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <parent link="${tf_prefix}link_6"/>
      <child link="${tf_prefix}ee_link"/>
    </joint>
  </xacro:macro>
</robot>
