"""rclcpp_components: a component container that loads ar4sim's executables as composable nodes."""
