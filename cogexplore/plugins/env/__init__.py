"""Environment backends (the ``env`` slot)."""
