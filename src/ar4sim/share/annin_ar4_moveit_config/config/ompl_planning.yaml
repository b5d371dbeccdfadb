# The OMPL planning pipeline of the AR4: the planner plugin, the adapters around it, every planner
# configuration a request may name, and which of them each planning group offers.
planning_plugins:
  - ompl_interface/OMPLPlanner

# Applied in this order before the planner runs; the first that fails ends the request.
request_adapters:
  - default_planning_request_adapters/CheckStartStateBounds
  - default_planning_request_adapters/CheckStartStateCollision
  - default_planning_request_adapters/ResolveConstraintFrames
  - default_planning_request_adapters/ValidateWorkspaceBounds

# Applied after a successful solve: time the path, then re-check every waypoint.
response_adapters:
  - default_planning_response_adapters/AddTimeOptimalParameterization
  - default_planning_response_adapters/ValidateSolution

# Kept for configurations written for ROS 1's start-state fixing; no adapter here reads it.
start_state_max_bounds_error: 0.1

# range 0.0 lets OMPL pick the step from the state space's extent.
planner_configs:
  SBLkConfigDefault:
    type: geometric::SBL
    range: 0.0
  ESTkConfigDefault:
    type: geometric::EST
    range: 0.0
    goal_bias: 0.05
  LBKPIECEkConfigDefault:
    type: geometric::LBKPIECE
    range: 0.0
    border_fraction: 0.9
    min_valid_path_fraction: 0.5
  BKPIECEkConfigDefault:
    type: geometric::BKPIECE
    range: 0.0
    border_fraction: 0.9
    failed_expansion_score_factor: 0.5
    min_valid_path_fraction: 0.5
  KPIECEkConfigDefault:
    type: geometric::KPIECE
    range: 0.0
    goal_bias: 0.05
    border_fraction: 0.9
    failed_expansion_score_factor: 0.5
    min_valid_path_fraction: 0.5
  RRTkConfigDefault:
    type: geometric::RRT
    range: 0.0
    goal_bias: 0.05
  RRTConnectkConfigDefault:
    type: geometric::RRTConnect
    range: 0.0
  RRTstarkConfigDefault:
    type: geometric::RRTstar
    range: 0.0
    goal_bias: 0.05
    delay_collision_checking: 1
  # OMPL's own parameter names; the upstream file spells the frontier keys "frountier...", which
  # OMPL never applied. Temperatures as numbers (upstream's 10e-10 and 10e-6 read as strings).
  TRRTkConfigDefault:
    type: geometric::TRRT
    range: 0.0
    goal_bias: 0.05
    max_states_failed: 10
    temp_change_factor: 2.0
    min_temperature: 1.0e-9
    init_temperature: 1.0e-5
    frontier_threshold: 0.0
    frontier_node_ratio: 0.1
    k_constant: 0.0
  PRMkConfigDefault:
    type: geometric::PRM
    max_nearest_neighbors: 10
  PRMstarkConfigDefault:
    type: geometric::PRMstar

ar_manipulator:
  default_planner_config: RRTConnectkConfigDefault
  planner_configs: &all_planner_configs
    - SBLkConfigDefault
    - ESTkConfigDefault
    - LBKPIECEkConfigDefault
    - BKPIECEkConfigDefault
    - KPIECEkConfigDefault
    - RRTkConfigDefault
    - RRTConnectkConfigDefault
    - RRTstarkConfigDefault
    - TRRTkConfigDefault
    - PRMkConfigDefault
    - PRMstarkConfigDefault
  # Motions are checked for collision every 1 % of the joint space's largest extent.
  longest_valid_segment_fraction: 0.01
  # No projection_evaluator: KPIECE-family planners use the state space's default projection.

ar_gripper:
  default_planner_config: RRTConnectkConfigDefault
  planner_configs: *all_planner_configs
