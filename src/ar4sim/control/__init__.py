"""Hardware components, resource manager, controller manager and controllers."""
