# Distance-weighted frontier utility: gain (unknown space around the point) x exp(-lambda x distance).
name: frontier_utility
target:
  # Minimum fused confidence of a detection of the task's target to head for it.
  confidence: 0.5
  # Minimum number of observations fused into the target track.
  min_observations: 1
  # A target detection already approached this close (m) without success is taken as false.
  give_up_radius_m: 1.0
revisit:
  # Visited positions within this xy distance (m) of a candidate count against it.
  radius_m: 1.5
  # Utility is multiplied by (1 - penalty) per visited position within radius_m.
  penalty: 0.8
# Distance decay lambda (1/m).
distance_decay: 0.15
# Radius (m) of the disc around a candidate in which unknown space counts as gain.
gain_radius_m: 2.5
# Spacing (m) of the gain samples.
gain_spacing_m: 0.25
# Heights (m above the floor) at which the disc is sampled.
gain_heights_m: [0.5, 1.2]
# Unknown samples hidden behind obstacles (checked every this many metres) do not count; 0 disables.
visibility_step_m: 0.25
# Sensor height (m above the floor) for the visibility test.
sensor_height_m: 0.7
# Score graph points too (otherwise only when no frontier has positive gain).
score_graph_points: false
