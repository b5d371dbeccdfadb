# State of a joint trajectory controller, published each update.

# Stamp: the controller update time.
std_msgs/Header header

string[] joint_names
# Set point (desired state).
trajectory_msgs/JointTrajectoryPoint reference
# Measured state.
trajectory_msgs/JointTrajectoryPoint feedback
# reference - feedback.
trajectory_msgs/JointTrajectoryPoint error
# What the controller commands.
trajectory_msgs/JointTrajectoryPoint output

string[] multi_dof_joint_names
trajectory_msgs/MultiDOFJointTrajectoryPoint multi_dof_reference
trajectory_msgs/MultiDOFJointTrajectoryPoint multi_dof_feedback
trajectory_msgs/MultiDOFJointTrajectoryPoint multi_dof_error
trajectory_msgs/MultiDOFJointTrajectoryPoint multi_dof_output
# Factor the trajectory runs at now (1.0 = nominal speed).
float64 speed_scaling_factor
