# The Pilz industrial motion planner pipeline (PTP, LIN, CIRC), as the AR4's MoveIt config lists
# it beside OMPL. ar4sim's move_group reads this file and does not plan with it (no Pilz planner
# here): requests naming pipeline "pilz" are answered with an error that says so.
planning_plugins:
  - pilz_industrial_motion_planner/CommandPlanner
request_adapters:
  - default_planning_request_adapters/CheckStartStateBounds
  - default_planning_request_adapters/CheckStartStateCollision
  - default_planning_request_adapters/ResolveConstraintFrames
  - default_planning_request_adapters/ValidateWorkspaceBounds
response_adapters:
  - default_planning_response_adapters/AddTimeOptimalParameterization
  - default_planning_response_adapters/ValidateSolution
capabilities: >-
  pilz_industrial_motion_planner/MoveGroupSequenceAction
  pilz_industrial_motion_planner/MoveGroupSequenceService
ar_manipulator:
  default_planner_config: PTP
start_state_max_bounds_error: 0.1
