"""How a launch runs things: OS processes, embedded nodes, their output, logs and the graph."""
