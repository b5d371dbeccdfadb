<?xml version="1.0"?>
<!-- Semantic description of the AR4 arm: its planning group, named poses and the link pairs that
     can never collide (or always touch) and so are never checked. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="ar_srdf" params="tf_prefix">
    <group name="ar_manipulator">
      <joint name="${tf_prefix}joint_1"/>
      <joint name="${tf_prefix}joint_2"/>
      <joint name="${tf_prefix}joint_3"/>
      <joint name="${tf_prefix}joint_4"/>
      <joint name="${tf_prefix}joint_5"/>
      <joint name="${tf_prefix}joint_6"/>
      <joint name="${tf_prefix}ee_joint"/>
    </group>

    <group_state name="home" group="ar_manipulator">
      <joint name="${tf_prefix}joint_1" value="0"/>
      <joint name="${tf_prefix}joint_2" value="0"/>
      <joint name="${tf_prefix}joint_3" value="0"/>
      <joint name="${tf_prefix}joint_4" value="0"/>
      <joint name="${tf_prefix}joint_5" value="0"/>
      <joint name="${tf_prefix}joint_6" value="0"/>
    </group_state>
    <group_state name="upright" group="ar_manipulator">
      <joint name="${tf_prefix}joint_1" value="0"/>
      <joint name="${tf_prefix}joint_2" value="-0.087"/>
      <joint name="${tf_prefix}joint_3" value="-1.4"/>
      <joint name="${tf_prefix}joint_4" value="0"/>
      <joint name="${tf_prefix}joint_5" value="0"/>
      <joint name="${tf_prefix}joint_6" value="0"/>
    </group_state>

    <disable_collisions link1="${tf_prefix}base_link" link2="${tf_prefix}link_1" reason="Adjacent"/>
    <disable_collisions link1="${tf_prefix}link_1" link2="${tf_prefix}link_2" reason="Adjacent"/>
    <disable_collisions link1="${tf_prefix}link_1" link2="${tf_prefix}link_3" reason="Never"/>
    <disable_collisions link1="${tf_prefix}link_2" link2="${tf_prefix}link_3" reason="Adjacent"/>
    <disable_collisions link1="${tf_prefix}link_3" link2="${tf_prefix}link_4" reason="Adjacent"/>
    <disable_collisions link1="${tf_prefix}link_3" link2="${tf_prefix}link_5" reason="Never"/>
    <disable_collisions link1="${tf_prefix}link_3" link2="${tf_prefix}link_6" reason="Never"/>
    <disable_collisions link1="${tf_prefix}link_4" link2="${tf_prefix}link_5" reason="Adjacent"/>
    <disable_collisions link1="${tf_prefix}link_5" link2="${tf_prefix}link_6" reason="Adjacent"/>
  </xacro:macro>
</robot>
