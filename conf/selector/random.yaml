# Uniform random choice among the candidates (seeded by the episode seed).
name: random
# Never draw object points.
exclude_objects: false
