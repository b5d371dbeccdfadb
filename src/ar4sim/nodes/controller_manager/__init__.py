"""The executables of package `controller_manager`: the manager node and `spawner`."""
