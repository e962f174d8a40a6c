# Offline semantic selector: goal-to-detection/description similarity (MiniLM or lexical) with geometry.
name: semantic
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
# Similarity backend: embedding (all-MiniLM-L6-v2; an error if not installed), auto (embedding if it
# loads, else lexical, recorded in the episode record), or lexical. Embeddings are cached on disk
# (exact vectors; torch loads only for phrases not cached yet) in $COGEXPLORE_EMBEDDING_CACHE, by
# default $XDG_CACHE_HOME/cogexplore/embeddings; COGEXPLORE_EMBEDDING_CACHE=off disables it.
backend: auto
# Similarities at or below this count as unrelated.
similarity_floor: 0.15
# product: exploration utility x (1 + semantic terms); sum: exploration + semantic terms.
combine: product
# Weight of exploration utility (frontier-ness, "new").
explore_weight: 1.0
# Weight of the relevance of detected objects near a candidate.
object_weight: 2.0
# Weight of the current scene description's relevance (for candidates near the robot).
scene_weight: 0.5
# Exploration utility of a frontier point.
frontier_utility: 1.0
# Exploration utility of a "new" graph point.
new_utility: 0.7
# Exploration utility of any other graph point.
graph_utility: 0.3
# Exploration utility is scaled by the unknown share of a disc of this radius (m); 0 disables.
gain_radius_m: 2.5
# Spacing (m) of the gain samples.
gain_spacing_m: 0.25
# Heights (m above the floor) of the gain samples.
gain_heights_m: [0.5, 1.2]
# Sensor height (m above the floor) for the visibility test.
sensor_height_m: 0.7
# Share of exploration utility kept when no unknown space is around a point.
gain_floor: 0.1
# Objects within this xy distance (m) of a candidate count for it.
object_radius_m: 3.0
# Scene relevance is credited with weight exp(-distance / scene_radius_m).
scene_radius_m: 4.0
# Distance decay lambda (1/m).
distance_decay: 0.1
