"""foxglove_bridge: the live graph served to the Foxglove app over its WebSocket protocol."""
