"""Geometry: fluid lattices, wall and dummy particle layers, and the built scene."""
