"""The node graph: Context, Node, topics, services, actions, parameters, clock, executors."""
