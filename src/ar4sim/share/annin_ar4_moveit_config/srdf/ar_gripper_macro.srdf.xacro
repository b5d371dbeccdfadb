<?xml version="1.0"?>
<!-- Semantic description of the AR4 gripper: its group, open and closed poses, the passive jaw
     and the pairs never checked for collision. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="ar_gripper_srdf" params="tf_prefix">
    <group name="ar_gripper">
      <link name="${tf_prefix}gripper_base_link"/>
      <link name="${tf_prefix}gripper_jaw1_link"/>
      <link name="${tf_prefix}gripper_jaw2_link"/>
      <joint name="${tf_prefix}gripper_jaw1_joint"/>
    </group>

    <group_state name="open" group="ar_gripper">
      <joint name="${tf_prefix}gripper_jaw1_joint" value="0.014"/>
    </group_state>
    <group_state name="closed" group="ar_gripper">
      <joint name="${tf_prefix}gripper_jaw1_joint" value="0.0"/>
    </group_state>

    <passive_joint name="${tf_prefix}gripper_jaw2_joint"/>

    <disable_collisions link1="${tf_prefix}gripper_base_link" link2="${tf_prefix}gripper_jaw1_link"
      reason="Adjacent"/>
    <disable_collisions link1="${tf_prefix}gripper_base_link" link2="${tf_prefix}gripper_jaw2_link"
      reason="Adjacent"/>
    <disable_collisions link1="${tf_prefix}gripper_jaw1_link" link2="${tf_prefix}gripper_jaw2_link"
      reason="Never"/>
    <disable_collisions link1="${tf_prefix}link_6" link2="${tf_prefix}gripper_base_link"
      reason="Adjacent"/>
    <disable_collisions link1="${tf_prefix}link_5" link2="${tf_prefix}gripper_base_link"
      reason="Never"/>
  </xacro:macro>
</robot>
