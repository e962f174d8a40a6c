name: vlm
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
# Cameras whose images are sent (empty = all, ordered left, front, right, then others).
cameras: []
# Tile the views side by side into one image (for single-image models such as LLaVA-1.5).
tile_images: true
# Downscale images so that their longer side is at most this many pixels (0 = keep size).
max_image_side: 0
# Tell the model which camera each view is (left/front/right) in the question text.
describe_layout: true
# Appended to every question.
answer_instruction: "Answer in one short sentence."
# Answers are cut to this many words.
max_answer_words: 40
# Completion token limit of one answer.
max_tokens: 96
# Extra parameters for the answering calls (temperature, ...).
llm_params: {}
