name: yolo_world
# Local path of the YOLO-World weights (e.g. yolov8s-worldv2.pt); required, never downloaded.
weights: ""
# Local path of Segment Anything weights (sam_b.pt, mobile_sam.pt); "" = depth-band masks.
sam_weights: ""
# Torch device for both models ("cpu", "cuda:0").
device: cpu
# YOLO-World score threshold.
conf_threshold: 0.1
# Non-maximum-suppression IoU threshold.
iou_threshold: 0.5
# Inference image size (pixels, longer side).
image_size: 640
# Depth band (m) around the box's central depth kept by the depth-band segmentation.
depth_band_m: 0.35
# Projections farther than this (m) are discarded.
max_range_m: 10.0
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
