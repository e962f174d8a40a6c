name: frontier
# Frontier clusters (8-connected free cells next to unknown space) smaller than this are noise.
min_frontier_cells: 5
# Long frontier clusters are cut into pieces of at most this size (metres); 0 keeps one point each.
frontier_split_m: 0.0
# An object is offered only if a reachable cell lies within this distance (metres) of its centroid.
object_snap_radius_m: 1.5
# Fill in each candidate's planned path length (grid geodesic from the robot, metres).
with_path_length: true
# Caps per kind; the list is ordered objects, then frontiers, each nearest first.
max_objects: 8
max_frontiers: 30
