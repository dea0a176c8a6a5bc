"""Exudyn side: kinematic-tree models of blade, rotor and helicopter, and their linearization."""
