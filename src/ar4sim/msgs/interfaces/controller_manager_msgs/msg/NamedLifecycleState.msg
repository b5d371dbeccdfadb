# Lifecycle state of one named controller or hardware component.

string name

lifecycle_msgs/State state
