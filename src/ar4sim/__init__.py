"""ar4sim: the dual-arm Annin AR4 ROS 2 system, simulated in MuJoCo, with no ROS install needed."""

__version__ = "0.1.0"
