"""The `ar4sim` command line, with the ros2 verbs."""
