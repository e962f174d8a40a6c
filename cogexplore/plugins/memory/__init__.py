"""Memories: what the selector remembers of its own past decisions."""
