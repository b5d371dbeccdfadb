# Jog command for a subset of joints (names are case-sensitive).
std_msgs/Header header

string[] joint_names

# Position deltas, same order as joint_names, m or rad.
float64[] displacements

# Velocities, same order as joint_names, m/s or rad/s.
float64[] velocities

float64 duration
