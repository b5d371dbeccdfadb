# Planned trajectories for a viewer to animate, from trajectory_start.

string model_id
RobotTrajectory[] trajectory
RobotState trajectory_start
