# A regular tile lattice over the mapped free space (not a GBPlanner graph) + frontiers + objects.
name: lattice
# Spacing (metres) of the sparse global graph over all mapped, reachable free space.
global_spacing_m: 2.0
# Spacing (metres) of the dense local points around the robot.
local_spacing_m: 0.8
# Dense local points are drawn within this distance (metres) of the robot.
local_radius_m: 5.0
# Standard deviation (metres) of the 2D Gaussian weight on a graph point's distance from the robot.
sigma_m: 6.0
# Keep probability far from the robot (the Gaussian's floor), so distant areas stay represented.
min_keep_prob: 0.12
# Graph points closer than this (metres) to the robot are not offered.
min_distance_m: 0.75
# A graph point farther than this (metres) from every graph point of the previous decision is "new".
new_threshold_m: 3.0
# New points skip the thinning (they are what the selector is told to prefer) and fill up to half of
# max_graph_points first.
keep_new: true
# Frontier clusters (8-connected free cells next to unknown space) smaller than this are noise.
min_frontier_cells: 5
# Long frontier clusters are cut into pieces of at most this size (metres); 0 keeps one point each.
frontier_split_m: 4.0
# An object is offered only if a reachable cell lies within this distance (metres) of its centroid.
object_snap_radius_m: 1.5
# Fill in each candidate's planned path length (grid geodesic from the robot, metres).
with_path_length: true
# Caps per kind and in total; the list is ordered objects, frontiers, graph points.
max_objects: 8
max_frontiers: 12
max_graph_points: 20
max_candidates: 40
