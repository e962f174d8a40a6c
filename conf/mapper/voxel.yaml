name: voxel
# Voxel edge length in metres.
resolution_m: 0.1
# Lowest and highest mapped heights (metres); rays are clipped to this slab.
z_min_m: -0.3
z_max_m: 3.0
# Fixed map extent [xmin, ymin, xmax, ymax] in metres; null lets the map grow as rays reach out.
bounds_m: null
# Probability of occupancy after a hit / a pass-through (OctoMap defaults).
prob_hit: 0.7
prob_miss: 0.4
# Clamping bounds of the occupancy probability (OctoMap defaults).
clamp_min: 0.1192
clamp_max: 0.971
# A voxel at or above this probability is occupied.
occupancy_threshold: 0.5
# Rays without a return clear free space up to this range (capped by the scan's max_range).
max_free_range_m: 10.0
# Observed voxels (free or hit) between these heights make a floor cell known. Keep the top below
# the lidar: rays passing above a low obstacle must not vouch for the floor under it.
floor_min_z_m: -0.1
free_max_z_m: 0.7
# Height band of the robot's body: any occupied voxel in it blocks the cell.
body_min_z_m: 0.1
body_max_z_m: 1.0
# Obstacles are inflated by this radius (the robot's footprint) in the 2D view ...
robot_radius_m: 0.35
# ... plus this margin, which absorbs the discretisation (a path point anywhere in a free cell, a
# surface anywhere in an occupied voxel).
inflation_margin_m: 0.05
# Extra room (metres) added around the needed extent whenever the grid grows.
grow_margin_m: 8.0
