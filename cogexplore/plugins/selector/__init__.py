"""Selectors: strategies that pick the next waypoint from the candidates."""
