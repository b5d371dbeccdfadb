# A region of space that adds cost to a state, and how much per unit volume.
float64 cost_density
geometry_msgs/Vector3 aabb_min
geometry_msgs/Vector3 aabb_max
