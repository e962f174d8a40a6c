# The template plugin's selector: the farthest "new" point, else the farthest frontier.
name: far_new
# A detection of the goal label at least this confident is chosen outright.
target_confidence: 0.6
# Points farther than this are not considered.
max_distance_m: 40.0
