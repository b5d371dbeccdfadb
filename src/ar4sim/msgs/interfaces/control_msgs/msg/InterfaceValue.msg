# Interface names, e.g. [position, velocity].
string[] interface_names
# One value per name, same order.
float64[] values
