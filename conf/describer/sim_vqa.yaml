name: sim_vqa
# Always asked first (the paper's two starter questions).
starter_questions:
  - "What is the general setting of the environment: domestic, industrial, natural?"
  - "What are the most prominent features visible in this environment?"
# Asked after the starters when no LLM writes questions ({target} = the task's target).
fixed_questions:
  - "Is there a {target} in the image?"
  - "What type of room or area is shown in the image?"
  - "Is there a door or a hallway visible in the image?"
# Fewest generated questions accepted; a shorter reply is padded from fixed_questions.
min_generated: 3
# Most generated questions kept.
max_generated: 5
# Prompt template that asks the LLM for the questions.
question_template: vqa_questions.j2
# Extra parameters for the question-writing LLM call (temperature, max_tokens, ...).
question_llm_params: {}
# The description keeps at most this many words.
max_words: 90
# An instance needs at least this many visible pixels (over all cameras) to be "seen".
min_object_pixels: 40
# Instances whose nearest visible point is farther than this (m) are not seen.
max_range_m: 8.0
# Regions covering less than this share of the region pixels are not mentioned.
min_region_share: 0.1
# Most object classes listed in the prominent-features answer.
max_listed_objects: 6
# Probability that an answer is corrupted (presence flipped, wrong room, invented object...).
hallucination_rate: 0.0
# Objects a hallucinated answer may invent.
hallucination_objects: [plant, window, sofa, fire extinguisher, table, door, bookshelf]
# Room types a hallucinated answer may claim.
hallucination_regions: [kitchen, living room, warehouse, classroom, office, hallway, lobby]
