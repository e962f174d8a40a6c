# VEFEP (the paper's baseline): GBPlanner exploration gain along candidate paths; stops at a confident target.
name: vefep
target:
  # Minimum fused confidence of a detection of the task's target to head for it.
  confidence: 0.5
  # Minimum number of observations fused into the target track.
  min_observations: 2
  # A target detection already approached this close (m) without success is taken as false.
  give_up_radius_m: 1.0
revisit:
  # Visited positions within this xy distance (m) of a candidate count against it.
  radius_m: 1.0
  # Utility is multiplied by (1 - penalty) per visited position within radius_m.
  penalty: 0.5
# Discount lambda (1/m) of a vertex's gain by its distance along the path.
length_decay: 0.1
# Sensor range (m): radius of the cylinder counted as a vertex's volumetric gain.
sensor_range_m: 5.0
# Spacing (m) of the gain samples.
sample_spacing_m: 0.5
# Heights (m above the floor) of the sample layers.
sample_heights_m: [0.4, 1.1, 1.8]
# Sensor height (m above the floor) for the visibility test.
sensor_height_m: 0.7
# Occlusion test: sensor-to-sample segments checked every this many metres (0 disables).
visibility_step_m: 0.25
# Read occlusion from the inflated traversability grid (thick walls) instead of the voxel map.
occlusion_from_grid: true
# Spacing (m) of the vertices sampled along each path.
vertex_spacing_m: 1.5
# At most this many vertices per path.
max_vertices_per_path: 8
# Evaluate at most this many candidates (the nearest).
max_paths: 40
# Let paths cross unknown cells.
allow_unknown: false
# Snap radius (m) for candidates off the traversable cells.
snap_radius_m: 1.5
