# Anthropic Claude-3-Haiku, as in the paper (CE-H). Needs ANTHROPIC_API_KEY in the environment.
model: claude-3-haiku-20240307
# litellm provider prefix (null: litellm infers Anthropic from the model name).
provider: null
# Base URL of the API (null = Anthropic's).
api_base: null
# NAME of the environment variable holding the API key (never the key itself).
api_key_env: ANTHROPIC_API_KEY
# Prompt additions under prompts/templates/families/claude/.
family: claude
# Sampling temperature.
temperature: 0.0
# Maximum tokens of one completion.
max_tokens: 512
# Seconds before one request is abandoned.
timeout_s: 60.0
# Retries after a rate limit, server error, timeout or connection error.
retries: 3
# First backoff delay in seconds; doubles after every retry.
backoff_s: 2.0
# Directory of the response cache for record/replay (null = no cache).
cache_dir: null
# readwrite = use and fill the cache; replay = cache only, a miss is an error.
cache_mode: readwrite
# Maximum concurrent requests from this process.
concurrency: 4
# Extra JSON fields sent with every request.
extra_body: {}
# Sampling seed passed to the provider (null = none).
seed: null
