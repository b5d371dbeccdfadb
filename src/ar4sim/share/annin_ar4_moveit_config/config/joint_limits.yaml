# Planning limits of the AR4: the arm joints at 60 deg/s and 30 deg/s^2, the gripper jaw in m/s.
joint_limits:
  joint_1: &arm_joint
    has_velocity_limits: true
    max_velocity: 1.0472
    has_acceleration_limits: true
    max_acceleration: 0.5236
    has_deceleration_limits: true
    max_deceleration: -0.5236
  joint_2: *arm_joint
  joint_3: *arm_joint
  joint_4: *arm_joint
  joint_5: *arm_joint
  joint_6: *arm_joint
  gripper_jaw1_joint:
    has_velocity_limits: true
    max_velocity: 0.05
    has_acceleration_limits: true
    max_acceleration: 0.1

cartesian_limits:
  max_trans_vel: 0.05
  max_trans_acc: 0.01
  max_trans_dec: -0.01
  max_rot_vel: 0.08727
