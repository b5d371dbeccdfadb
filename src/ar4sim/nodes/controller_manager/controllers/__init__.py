"""The graph side of each controller type: its node's topics, services and actions."""
