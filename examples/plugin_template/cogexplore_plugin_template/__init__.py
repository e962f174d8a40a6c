"""A template third-party cogexplore plugin package."""
