# OpenAI GPT-3.5-Turbo, as in the paper (CE-3.5). Needs OPENAI_API_KEY in the environment.
model: gpt-3.5-turbo-0125
# litellm provider prefix (null: litellm infers OpenAI from the model name).
provider: null
# Base URL of the API (null = OpenAI's).
api_base: null
# NAME of the environment variable holding the API key (never the key itself).
api_key_env: OPENAI_API_KEY
# Prompt additions under prompts/templates/families/gpt/.
family: gpt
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
