"""The MuJoCo world: SDF worlds, spawning, stepping, the simulated clock, rendering."""
