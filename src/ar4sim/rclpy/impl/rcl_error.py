"""RCLError: what rclpy's extension raises when rcl refuses a call (a RuntimeError)."""


class RCLError(RuntimeError):
    """rcl refused a call (e.g. shutting down a context twice)."""
