"""Types, slot interfaces, the plugin registry, the exploration loop and metrics."""
