"""Internals of the rclpy-compatible layer: the boundary to message conversion."""
