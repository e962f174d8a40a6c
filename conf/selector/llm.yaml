# CogExplore: a language model picks the next waypoint by filling in a form (needs llm=...).
name: llm
# Prompt template of the selection call (family overrides are picked automatically).
template: explore.j2
# Prompt template of the corrective re-ask.
reask_template: explore_reask.j2
# Ask once more, saying what was wrong, when a reply names no usable point.
reask: true
# Who chooses when a reply is unusable or the call fails transiently (recorded as a fallback):
# nearest (nearest new/frontier point) or random. A rejected request (key, model) aborts instead.
fallback: nearest
# Reject choices within this distance (m) of recently chosen points (0 = off, as in the paper).
avoid_recent_radius_m: 0.0
# How many recent choices the guard above looks at.
avoid_recent_count: 10
# Constrain replies to the form with a GBNF grammar: auto (when the LLM supports it), always, never.
grammar: auto
# Longest free-text field the grammar admits, characters.
grammar_field_chars: 240
