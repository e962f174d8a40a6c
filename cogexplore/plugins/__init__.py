"""Built-in strategies. Each subpackage is one slot; plugins never import each other."""
