std_msgs/Header header

# Resource (joint) names.
string[] joint_names
# Interface names and values, one entry per joint in joint_names.
InterfaceValue[] interface_values
