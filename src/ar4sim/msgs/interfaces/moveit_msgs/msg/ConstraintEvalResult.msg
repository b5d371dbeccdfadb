# Whether one constraint holds for a state, and how far the state is from it.
bool result
float64 distance
