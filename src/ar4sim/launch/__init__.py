"""Launch descriptions, actions and substitutions with the ROS 2 launch API."""
