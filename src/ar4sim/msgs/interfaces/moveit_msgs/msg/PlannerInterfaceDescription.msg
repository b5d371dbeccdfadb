# A planning interface (a pipeline's planner plugin) and the planner ids it offers.
string name

# The pipeline it belongs to (empty: the default one)
string pipeline_id

string[] planner_ids
