# Planner parameters as text, one entry per key; the three arrays run in parallel.

# Parameter names (as many as values)
string[] keys

# Parameter values, as text (as many as keys)
string[] values

# What each parameter means (may be left empty)
string[] descriptions
