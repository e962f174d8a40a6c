# Reference: follows the ground-truth shortest path (the A* direct path). Reads the ground truth.
name: oracle
# Fallback radius (m) when the ground truth has no path: the nearest unvisited point.
visited_radius_m: 1.0
# Cut the path where it first enters the success region (no overshoot between sensing steps).
trim_to_success: true
