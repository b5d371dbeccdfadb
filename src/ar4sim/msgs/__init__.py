"""ROS 2 message types, CDR, type hashes and YAML conversion."""
