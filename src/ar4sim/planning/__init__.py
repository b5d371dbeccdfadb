"""move_group's logic without the graph.

Planning scene, collision checking, kinematics, OMPL planners, time parameterisation.
"""
