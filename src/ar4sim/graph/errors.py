"""The root exception of the node graph."""


class GraphError(Exception):
    """Something in the node graph (names, arguments, parameters, nodes, transport) went wrong."""
