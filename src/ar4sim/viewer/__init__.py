"""Seeing the arms: the web viewer that stands in for RViz, and the Gazebo-window stand-in."""
