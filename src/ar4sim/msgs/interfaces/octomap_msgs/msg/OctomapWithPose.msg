# An octree map placed at origin in the header frame.

std_msgs/Header header
geometry_msgs/Pose origin
octomap_msgs/Octomap octomap
