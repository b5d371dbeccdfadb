"""ClockType: which time a clock tells (the graph's enum, numbered as rcl)."""

from ar4sim.graph.clock import ClockType

__all__ = ["ClockType"]
