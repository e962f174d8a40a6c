# GBPlanner's graphs (a random local graph, a sparse global graph kept across decisions, frontier
# vertices by volumetric gain), then the paper's steps (new labels, Gaussian thinning, objects).
# Sources: ntnu-arl/gbplanner_ros at commit 77afce5, file gbplanner/config/smb/gbplanner_config.yaml
# (the ground robot, SuperMegaBot: "smb.yaml:<line>" below) and gbplanner/src/rrg.cpp ("rrg.cpp:<line>").
name: gbplanner
# Half side (m) of the local sampling box: LocalAdaptiveExp min/max_val ±10 in x, y (smb.yaml:47-50;
# PlanningParams type kAdaptiveExploration, smb.yaml:111). The PCA box adaptation is not reimplemented.
local_half_extent_m: 10.0
# edge_length_min / edge_length_max (smb.yaml:116-117); rrg.cpp:523-530 steers a draw to the max.
edge_length_min_m: 0.1
edge_length_max_m: 3.0
# nearest_range, nearest_range_min, nearest_range_max (smb.yaml:123-125; used as in rrg.cpp:622-634).
nearest_range_m: 2.5
nearest_range_min_m: 0.1
nearest_range_max_m: 3.0
# num_vertices_max, num_edges_max, num_loops_max, num_loops_cutoff (smb.yaml:119-122; loop rrg.cpp:1103-1131).
num_vertices_max: 500
num_edges_max: 5000
num_loops_max: 20000
num_loops_cutoff: 2000
# Ours (GBPlanner adds executed paths and frontiers to its global graph): a local vertex joins the
# global graph when farther than this (m) from every global vertex.
global_spacing_m: 2.0
# Ours: the robot's cell is replaced by the nearest FREE cell within this distance (m) as the root.
root_snap_m: 1.0
lidar:
  # The robot's own lidar (env.lidar of the simulator); the fallbacks are GBPlanner's VLP16
  # (max_range 20, vertical fov pi/6, smb.yaml:20,23) for environments without env.lidar.
  max_range_m: ${oc.select:env.lidar.max_range_m,20.0}
  fov_down_deg: ${oc.select:env.lidar.fov_down_deg,15.0}
  fov_up_deg: ${oc.select:env.lidar.fov_up_deg,15.0}
  height_m: ${oc.select:env.lidar.height_m,0.7}
  # Gain-ray resolution 5 degrees both ways (smb.yaml:24).
  h_res_deg: 5.0
  v_res_deg: 5.0
  # Step along a gain ray: the map voxel, tsdf_voxel_size 0.2 (gbplanner/config/smb/voxblox_sim_config.yaml:5)
  # x ray_cast_step_size_multiplier 1.0 (smb.yaml:139); non-uniform ray cast (smb.yaml:138).
  step_m: 0.2
  nonuniform: true
# frontier_percentage_threshold (smb.yaml:25; the test of planner_common/src/params.cpp:426-433).
frontier_percentage_threshold: 0.05
# cluster_vertices_for_gain with clustering_radius 0.5 (smb.yaml:142-143): the next vertex without a
# gain (leaves first) is cast and lends its gain to every gainless vertex within the radius (rrg.cpp:2763-2822).
gain_cluster_radius_m: 0.5
# List every reachable vertex unthinned: on when the selector asks for it (selector=vefep does).
full_graph: ${oc.select:selector.wants_full_graph,false}
# --- the paper's steps on top (as in candidates=lattice) ---
# Frontier points: frontier vertices at least this far apart (m), the highest gain first.
frontier_spacing_m: 2.0
# Standard deviation (m) of the 2D Gaussian weight on a graph point's distance from the robot.
sigma_m: 6.0
# Keep probability far from the robot (the Gaussian's floor), so distant areas stay represented.
min_keep_prob: 0.12
# Graph points closer than this (m) to the robot are not offered.
min_distance_m: 0.75
# A graph point farther than this (m) from every graph point of the previous decision is "new".
new_threshold_m: 3.0
# New points skip the thinning and fill up to half of max_graph_points first.
keep_new: true
# An object is offered only if a reachable cell lies within this distance (m) of its centroid.
object_snap_radius_m: 1.5
# Caps per kind and in total; the list is ordered objects, frontiers, graph points.
max_objects: 8
max_frontiers: 12
max_graph_points: 20
max_candidates: 40
