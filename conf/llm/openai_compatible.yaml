# Any OpenAI-compatible server: Ollama (http://127.0.0.1:11434/v1), vLLM, llama.cpp's llama-server.
# Example: llm=openai_compatible llm.api_base=http://127.0.0.1:11434/v1 llm.model=llama3.1:8b
# The model name as the server knows it (llama.cpp ignores it; Ollama and vLLM need it).
model: default
# litellm provider prefix: "openai" routes to the api_base below with the OpenAI protocol.
provider: openai
# Base URL of the server's OpenAI-compatible API.
api_base: http://127.0.0.1:8080/v1
# NAME of the environment variable holding the API key (null = the server needs none).
api_key_env: null
# Prompt additions: default, gpt, claude, or your own under prompts/templates/families/<family>/.
family: default
# Sampling temperature.
temperature: 0.0
# Maximum tokens of one completion.
max_tokens: 512
# Seconds before one request is abandoned.
timeout_s: 120.0
# Retries after a rate limit, server error, timeout or connection error.
retries: 2
# First backoff delay in seconds; doubles after every retry.
backoff_s: 1.0
# Directory of the response cache for record/replay (null = no cache).
cache_dir: null
# readwrite = use and fill the cache; replay = cache only, a miss is an error.
cache_mode: readwrite
# Maximum concurrent requests from this process.
concurrency: 2
# Extra JSON fields sent with every request (e.g. {top_k: 40} for llama.cpp).
extra_body: {}
# Sampling seed passed to the server (null = none).
seed: null
# The server accepts GBNF grammars (llama.cpp): the selector then constrains replies to the form.
grammar: false
