"""Finite-element side (numpy/scipy): section properties, rotating 3D beam elements, blade and helicopter assembly."""
