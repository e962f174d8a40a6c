"""Candidate generators: the numbered graph, frontier and object points the selector picks from."""
