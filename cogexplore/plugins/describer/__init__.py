"""Describer plugins: VQA-style scene descriptions (the paper's D)."""
