name: sim
# Minimum query/class similarity (core.labels.query_class_score) counted as a true match.
match_threshold: 0.75
# Instances whose median depth is beyond this (m) are never detected.
max_range_m: 10.0
# Detection probability of a close, large, exactly matching object.
p_detect_max: 0.95
# Distance (m) at which the range factor of the detection probability is one half.
range_mid_m: 7.0
# Width (m) of the logistic fall-off of the range factor.
range_width_m: 1.0
# Visible pixel area at which the area factor is one half (factor = a / (a + this)).
area_half_px: 60.0
# Instances with fewer visible pixels are never detected.
min_pixels: 6
# Multiplies every confusion weight (0 disables confusions; >1 a trigger-happy detector).
false_positive_scale: 1.0
# Object class -> {requested label it is mistaken for: weight}. Entries merge into the built-in
# table (cogexplore.plugins.detector.sim.DEFAULT_CONFUSIONS); set a weight to 0 to remove one.
confusions:
  red bin: {fire extinguisher: 0.6}
  fire alarm: {fire extinguisher: 0.4}
  exit sign: {fire extinguisher: 0.15}
  vending machine: {fire extinguisher: 0.2}
  trash can: {fire extinguisher: 0.1, red bin: 0.3}
  fire extinguisher: {red bin: 0.3, fire alarm: 0.2}
  side table: {coffee table: 0.6}
  end table: {coffee table: 0.5}
  table: {coffee table: 0.35, desk: 0.3}
  desk: {coffee table: 0.25, table: 0.3}
  bench: {coffee table: 0.3, sofa: 0.2}
  coffee table: {table: 0.3, desk: 0.2}
  chair: {office chair: 0.5}
  stool: {chair: 0.4, office chair: 0.2}
  armchair: {office chair: 0.35, sofa: 0.3}
  office chair: {chair: 0.3}
  cabinet: {bookshelf: 0.3}
  filing cabinet: {bookshelf: 0.3, cabinet: 0.3}
  locker: {bookshelf: 0.2, cabinet: 0.3}
  shelf: {bookshelf: 0.5}
  bookshelf: {cabinet: 0.2}
  projector screen: {whiteboard: 0.4}
  blackboard: {whiteboard: 0.3}
  poster: {whiteboard: 0.3}
  whiteboard: {projector screen: 0.3}
  marker: {whiteboard eraser: 0.3}
  book: {whiteboard eraser: 0.3}
  stapler: {whiteboard eraser: 0.3}
  box: {whiteboard eraser: 0.15}
  monitor: {tv: 0.4, laptop: 0.2}
  tv: {monitor: 0.4}
  tree: {plant: 0.4}
  refrigerator: {cabinet: 0.2}
# Object class -> extra words that name it (a request for the word is a true match); merges into
# cogexplore.plugins.detector.sim.DEFAULT_SYNONYMS.
synonyms:
  fire extinguisher: [extinguisher]
  fire alarm: [alarm, fire alarm pull station]
  exit sign: [exit]
  red bin: [bin, waste basket]
  trash can: [bin, garbage can, waste basket]
  desk: [work desk]
  table: [dining table, meeting table]
  coffee table: [low table]
  chair: [seat]
  armchair: [lounge chair]
  bookshelf: [shelf]
  cabinet: [storage cabinet]
  filing cabinet: [file cabinet]
  blackboard: [chalkboard]
  projector screen: [screen]
  whiteboard eraser: [dry eraser]
  marker: [pen, whiteboard marker]
  book: [textbook]
  laptop: [computer]
  monitor: [display]
  bench: [park bench]
  coffee machine: [coffee maker]
  counter: [kitchen counter]
  sink: [washbasin]
  reception desk: [front desk]
  water fountain: [drinking fountain]
  backpack: [bag]
# Per camera and frame, probability of a spurious detection on random background (clutter).
clutter_rate: 0.02
# Mean confidence of a true detection of average visibility.
conf_true_mean: 0.62
# Extra true-detection confidence per unit of visibility quality above 0.5.
conf_true_gain: 0.3
# Mean confidence of a false detection.
conf_false_mean: 0.4
# Standard deviation of detection confidences (true and false overlap).
conf_std: 0.12
# Detections below this confidence are dropped (the detector's score threshold).
min_confidence: 0.15
# Use the median mask depth when the centroid pixel has no valid depth.
fallback_to_mask_depth: true
# Cameras to run on (empty = all cameras of the observation).
cameras: []
# Track association and confidence-weighted-median filtering.
fusion:
  # A projection joins the nearest same-label track whose estimate is within this distance (m).
  gate_m: 1.0
  # Projections kept per track for the weighted median (the filter window).
  history: 30
  # Two same-label tracks whose estimates come closer than this (m) are merged.
  merge_m: 0.5
  # Tracks with fewer observations are not reported by object_points().
  min_observations: 1
