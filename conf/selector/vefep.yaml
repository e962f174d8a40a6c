# VEFEP (the paper's baseline): GBPlanner's exploration gain on the paths of its own graph, the best
# path driven to the horizon, then re-planned; stops at a confident target detection.
# Sources: ntnu-arl/gbplanner_ros at commit 77afce5: gbplanner/config/smb/gbplanner_config.yaml (the
# ground robot, "smb.yaml:<line>"), gbplanner/src/rrg.cpp ("rrg.cpp:<line>"),
# planner_common/src/trajectory.cpp ("trajectory.cpp:<line>").
name: vefep
target:
  # Minimum fused confidence of a detection of the task's target to head for it (the paper's rule).
  confidence: 0.5
  # Minimum number of observations fused into the target track.
  min_observations: 2
  # A target detection already approached this close (m) without success is taken as false.
  give_up_radius_m: 1.0
# gammaD: path_length_penalty (smb.yaml:131), applied as exp(-gammaD * distance along the path) (rrg.cpp:1466-1497).
path_length_penalty: 0.07
# gammaS: path_direction_penalty (smb.yaml:132), applied as exp(-gammaS * S) (rrg.cpp:1509-1515).
path_direction_penalty: 0.3
# unknown_voxel_gain (smb.yaml:137); free_voxel_gain and occupied_voxel_gain are 0 (smb.yaml:135-136).
unknown_voxel_gain: 60.0
# S(sigma, sigma_e): DTW distance to the straight path along the exploring direction, resampled every
# 0.2 m and divided by the squared length (rrg.cpp:1512-1514, trajectory.cpp:74-103). Note: that code
# fills the reference with one repeated end point (p0 + u*n for every i); we use the straight
# segment it describes (points evenly spaced along the heading from p0).
direction_step_m: 0.2
# Exploring direction: kAlpha 0.3, kMinDist 0.75 m (rrg.cpp:4464-4477).
direction_alpha: 0.3
direction_min_motion_m: 0.75
# traverse_length_max (smb.yaml:151): the best path is cut after its first vertex beyond it (rrg.cpp:3804-3810).
traverse_length_max_m: 6.0
# kGDistancePenalty of the global planner's frontier choice (rrg.cpp:5079-5081).
global_distance_penalty: 0.01
# cluster_vertices_for_gain, clustering_radius 0.5 (smb.yaml:142-143; greedy, rrg.cpp:2763-2822), for the
# vertices the generator did not cast already (it hands its counts on in Candidate.view_gain).
gain_cluster_radius_m: 0.5
lidar:
  # The robot's own lidar (env.lidar); fallbacks: GBPlanner's VLP16, max_range 20, vertical fov pi/6 (smb.yaml:20,23).
  max_range_m: ${oc.select:env.lidar.max_range_m,20.0}
  fov_down_deg: ${oc.select:env.lidar.fov_down_deg,15.0}
  fov_up_deg: ${oc.select:env.lidar.fov_up_deg,15.0}
  height_m: ${oc.select:env.lidar.height_m,0.7}
  # Gain-ray resolution 5 degrees (smb.yaml:24); step: the map voxel, tsdf_voxel_size 0.2
  # (gbplanner/config/smb/voxblox_sim_config.yaml:5) x ray_cast_step_size_multiplier 1.0 (smb.yaml:139);
  # non-uniform ray cast (smb.yaml:138; schedule planner_common/src/voxblox/voxblox_alt_impl.cpp:459-500).
  h_res_deg: 5.0
  v_res_deg: 5.0
  step_m: 0.2
  nonuniform: true
# Ask candidates=gbplanner to list its whole graph, unthinned (its full_graph reads this).
wants_full_graph: true
# Only for generators without graph paths (candidates=lattice, frontier): A*-planned paths, vertices
# every vertex_spacing_m, at most max_vertices_per_path, for the max_paths nearest candidates.
vertex_spacing_m: 1.5
max_vertices_per_path: 8
max_paths: 40
allow_unknown: false
snap_radius_m: 1.5
