"""Mappers: lidar scans to a 3D occupancy map and its 2D traversable-floor view."""
