"""The `rviz2` executable: the web viewer started the way a launch file starts RViz."""
