"""Porous structures (thesis chapter 6): properties, zones, the interface treatment."""
