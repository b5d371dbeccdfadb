"""lifecycle: the managed talker of ROS 2's lifecycle demo."""
