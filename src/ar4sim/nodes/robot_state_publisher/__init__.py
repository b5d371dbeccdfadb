"""Package `robot_state_publisher`: tf of a URDF robot from its joint states."""
