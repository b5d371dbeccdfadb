"""The Annin AR4 real-arm drivers: Teensy arm and Nano gripper links, components and guard."""
