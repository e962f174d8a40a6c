# The built-in simulator: a Spot-like robot in YAML scenes, lidar and three cameras by ray casting.
name: sim
# Directories searched for scene files before the built-in scenes (office1, office2, school).
scene_dirs: []
robot:
  # Body radius; the ground-truth traversability is inflated by it.
  radius_m: 0.35
  # Obstacles whose bottom is above this height (door lintels, shelves on walls) do not block motion.
  body_height_m: 0.7
  # Contact when clearance < radius - tolerance (absorbs the planners' grid discretisation).
  collision_tolerance_m: 0.05
  # Walking speed in m/s.
  max_speed_mps: 1.0
  # Turning speed in place, degrees per second.
  turn_rate_dps: 90.0
  # Collision-check step along a path, metres.
  step_m: 0.05
lidar:
  # Sensor height above the floor.
  height_m: 0.75
  # Vertical beams, evenly spread over [-fov_down_deg, +fov_up_deg].
  beams: 16
  # Lowest beam below the horizon, degrees.
  fov_down_deg: 15.0
  # Highest beam above the horizon, degrees.
  fov_up_deg: 15.0
  # Horizontal angular step, degrees (360 / step azimuth bins).
  azimuth_resolution_deg: 1.0
  # Returns beyond this range are reported as inf.
  max_range_m: 30.0
  # Returns closer than this are reported as inf.
  min_range_m: 0.1
cameras:
  # Image width in pixels.
  width: 160
  # Image height in pixels.
  height: 120
  # Horizontal field of view of each camera, degrees.
  hfov_deg: 90.0
  # Optical centre above the floor.
  height_m: 0.7
  # Surfaces farther than this read as inf depth.
  max_depth_m: 40.0
  # The body cameras (front, left, right as on the paper's Spot: no rear camera).
  rigs:
    - {name: front, yaw_offset_deg: 0.0, pitch_deg: 0.0}
    - {name: left, yaw_offset_deg: 90.0, pitch_deg: 0.0}
    - {name: right, yaw_offset_deg: -90.0, pitch_deg: 0.0}
noise:
  # Gaussian range noise per lidar return, metres (seeded from the episode seed).
  lidar_range_std_m: 0.0
  # Probability that a lidar return is lost.
  lidar_dropout: 0.0
  # Gaussian depth noise per camera pixel, metres.
  depth_std_m: 0.0
# Render camera frames in every observation (off: lidar only, much faster).
cameras_enabled: true
