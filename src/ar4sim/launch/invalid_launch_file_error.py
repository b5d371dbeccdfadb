"""`launch.invalid_launch_file_error`: the error a launch file that cannot be loaded raises."""

from ar4sim.launch.errors import InvalidLaunchFileError

__all__ = ["InvalidLaunchFileError"]
