# The last N decisions, each compressed to a 50-100 word note (by the LLM when there is one).
name: window
# Entries kept (the paper's memory window: 10).
length: 10
# Compress with the LLM when the run has one (false = always the deterministic summary).
use_llm: true
# Prompt template of the compression call.
template: memory_compress.j2
# Target length of a compressed entry, words.
min_words: 50
# Upper bound: longer LLM summaries are cut to this many words.
max_words: 100
# Characters of the justification kept by the deterministic summary.
justification_chars: 240
