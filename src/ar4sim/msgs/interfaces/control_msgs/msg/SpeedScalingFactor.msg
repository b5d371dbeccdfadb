# Speed factor for trajectory execution: 1.0 nominal, 0.0 paused.
# Negative values are invalid; receivers must reject them.

float64 factor
