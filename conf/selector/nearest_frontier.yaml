# Yamauchi's nearest frontier: the closest frontier point; a confident target detection first.
name: nearest_frontier
target:
  # Minimum fused confidence of a detection of the task's target to head for it.
  confidence: 0.5
  # Minimum number of observations fused into the target track.
  min_observations: 1
  # A target detection already approached this close (m) without success is taken as false.
  give_up_radius_m: 1.0
# Frontiers and graph points within this xy distance (m) of a visited position are skipped.
visited_radius_m: 1.0
