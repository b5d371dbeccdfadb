"""Package `ros_gz_bridge`: `parameter_bridge`, which maps Gazebo topics to ROS topics."""
