# MoveIt Servo for gamepad teleoperation of the AR4 arm group.
# Values as the AR4 examples' joystick package has them; joint_topic and command_out_topic name
# the one-arm system in the root namespace (the multi-arm launch points them at each arm).

# Outgoing commands
publish_period: 0.04          # s between outgoing commands (25 Hz)
max_expected_latency: 0.2     # s from a command to the arm acting on it
command_in_type: "speed_units"  # incoming commands in m/s and rad/s ("unitless": -1..1)
scale:                        # only read for "unitless" commands
  linear: 0.4                 # m/s at full deflection
  rotational: 0.8             # rad/s at full deflection
  joint: 0.5                  # rad/s at full deflection, joint commands
incoming_command_timeout: 0.5  # s without a command before servo halts
command_out_type: trajectory_msgs/JointTrajectory
publish_joint_positions: true
publish_joint_velocities: true
publish_joint_accelerations: false

# Smoothing of outgoing commands
use_smoothing: true

# move_group keeps the primary planning scene; servo only follows it
is_primary_planning_scene_monitor: false
check_octomap_collisions: false

move_group_name: ar_manipulator

# Singularities and joint limits
lower_singularity_threshold: 50.0      # condition number where slowing starts
hard_stop_singularity_threshold: 80.0  # condition number where motion stops
leaving_singularity_threshold_multiplier: 2.0
joint_limit_margins: [0.05]            # rad kept from each position limit

# Topics
cartesian_command_in_topic: ~/delta_twist_cmds
joint_command_in_topic: ~/delta_joint_cmds
joint_topic: /joint_states
status_topic: ~/status
command_out_topic: /joint_trajectory_controller/joint_trajectory

# Collision checking of the whole arm
check_collisions: false
collision_check_rate: 10.0                 # Hz
self_collision_proximity_threshold: 0.01   # m where slowing starts near itself
scene_collision_proximity_threshold: 0.02  # m where slowing starts near the scene

halt_all_joints_in_cartesian_mode: false
