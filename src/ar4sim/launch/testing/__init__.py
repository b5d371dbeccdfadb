"""Tiny executables (package `ar4sim_testing`) for checking how launches start and stop nodes."""
