# Planning limits of the AR4, handed to move_group as a parameters file: the arm joints at
# 60 deg/s and 30 deg/s^2, the gripper jaw in m/s. Position limits stay the URDF's.
# `$(var tf_prefix)` is replaced by the launch file (ParameterFile with substitutions).
/**/move_group:
  ros__parameters:
    robot_description_planning:
      joint_limits:
        $(var tf_prefix)joint_1:
          has_velocity_limits: true
          max_velocity: 1.0472
          has_acceleration_limits: true
          max_acceleration: 0.5236
          has_deceleration_limits: true
          max_deceleration: -0.5236
        $(var tf_prefix)joint_2:
          has_velocity_limits: true
          max_velocity: 1.0472
          has_acceleration_limits: true
          max_acceleration: 0.5236
          has_deceleration_limits: true
          max_deceleration: -0.5236
        $(var tf_prefix)joint_3:
          has_velocity_limits: true
          max_velocity: 1.0472
          has_acceleration_limits: true
          max_acceleration: 0.5236
          has_deceleration_limits: true
          max_deceleration: -0.5236
        $(var tf_prefix)joint_4:
          has_velocity_limits: true
          max_velocity: 1.0472
          has_acceleration_limits: true
          max_acceleration: 0.5236
          has_deceleration_limits: true
          max_deceleration: -0.5236
        $(var tf_prefix)joint_5:
          has_velocity_limits: true
          max_velocity: 1.0472
          has_acceleration_limits: true
          max_acceleration: 0.5236
          has_deceleration_limits: true
          max_deceleration: -0.5236
        $(var tf_prefix)joint_6:
          has_velocity_limits: true
          max_velocity: 1.0472
          has_acceleration_limits: true
          max_acceleration: 0.5236
          has_deceleration_limits: true
          max_deceleration: -0.5236
        $(var tf_prefix)gripper_jaw1_joint:
          has_velocity_limits: true
          max_velocity: 0.05
          has_acceleration_limits: true
          max_acceleration: 0.1
          has_deceleration_limits: true
          max_deceleration: -0.1
      # Read only by the Pilz planner, which the multi-arm launch does not load.
      cartesian_limits:
        max_trans_vel: 0.05
        max_trans_acc: 0.01
        max_trans_dec: -0.01
        max_rot_vel: 0.08727
