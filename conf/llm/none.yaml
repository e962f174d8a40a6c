# No language model: LLM-backed plugins fall back to their offline behaviour.
model: null
