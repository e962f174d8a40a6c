"""The one gateway to language models: a thin, accountable layer over litellm.

:class:`LLMClient.complete` adds what every caller needs around a chat completion: a timeout,
retries with exponential backoff on transient failures (rate limits, server errors, timeouts,
connection errors), token and cost accounting, an on-disk response cache for record/replay, and a
concurrency limit. A request the provider rejects (authentication, unknown model, invalid request,
no permission) raises :class:`LLMRejectedError` at once: it is not retried, and callers do not fall
back on it, so a misconfigured model stops the run instead of being replaced by a fallback.
litellm is imported lazily (it is slow to import, and without
``LITELLM_LOCAL_MODEL_COST_MAP`` it fetches its price list from the network at import time).

API keys are read from the environment variable *named* by ``api_key_env`` at call time; the key
itself never enters a config, a log line, an error message, a cache file or a result.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import os
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cogexplore.core.errors import ConfigError, LLMError, LLMRejectedError
from cogexplore.core.types import LLMUsage

#: Bump when the cache file layout or key recipe changes.
CACHE_VERSION = 1

# Set as early as possible: whoever imports litellm first, it must not fetch prices from the network.
os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")


@dataclass
class LLMConfig:
    """Settings of the run's language model (config group ``conf/llm/``)."""

    # Model name as the provider knows it (null = no language model).
    model: str | None = None
    # litellm provider prefix: "openai" for any OpenAI-compatible server (Ollama, vLLM, llama.cpp).
    provider: str | None = None
    # Base URL of the API (e.g. http://127.0.0.1:8080/v1); null = the provider's default.
    api_base: str | None = None
    # NAME of the environment variable holding the API key (never the key itself).
    api_key_env: str | None = None
    # Model family: selects prompt additions under prompts/templates/families/<family>/.
    family: str = "default"
    # Sampling temperature.
    temperature: float = 0.0
    # Maximum tokens of one completion.
    max_tokens: int = 512
    # Seconds before one request is abandoned (counts as a retryable failure).
    timeout_s: float = 60.0
    # Retries after a transient failure (rate limit, 5xx, timeout, connection error).
    retries: int = 3
    # First backoff delay in seconds; doubles after every retry.
    backoff_s: float = 1.0
    # Directory of the on-disk response cache (null = no cache).
    cache_dir: str | None = None
    # "readwrite" = use and fill the cache; "replay" = cache only, a miss is an error.
    cache_mode: str = "readwrite"
    # Maximum concurrent requests from this process.
    concurrency: int = 4
    # Extra JSON fields sent with every request (server-specific options).
    extra_body: dict[str, Any] = field(default_factory=dict)
    # Sampling seed passed to the provider (null = none).
    seed: int | None = None
    # The server accepts GBNF grammars (llama.cpp): callers may constrain replies to a form.
    grammar: bool = False
    # Start a local server for the model: null or "llama_cpp".
    server: str | None = None
    # GGUF model file for the local server (null = locate the bundled SmolLM2 model).
    model_path: str | None = None
    # CPU threads of the local server.
    server_threads: int = 1
    # Context window of the local server, tokens.
    server_ctx: int = 8192
    # Seconds to wait for the local server to become healthy.
    server_start_timeout_s: float = 120.0
    # Extra command-line arguments of llama-server. "--no-repack" avoids AMX kernels, which crash
    # (SIGILL) on VMs that advertise AMX without enabling it.
    server_args: list[str] = field(default_factory=lambda: ["--no-repack"])

    @classmethod
    def from_mapping(cls, params: Any) -> "LLMConfig":
        """Validate a dict / DictConfig (e.g. ``cfg.llm``) into an LLMConfig; unknown keys are errors."""
        if isinstance(params, LLMConfig):
            return params
        from cogexplore.core.registry import merge_config

        return merge_config(cls, params or {}, where="llm")

    @property
    def route(self) -> str:
        """The model string litellm routes by (``provider/model``)."""
        if not self.model:
            raise ConfigError("llm: no model configured")
        return f"{self.provider}/{self.model}" if self.provider else self.model


@dataclass
class LLMResponse:
    """One completion: its text, the accounting of the call and whether it came from the cache."""

    text: str
    usage: LLMUsage
    cached: bool
    model: str
    #: Failed attempts before this reply (retried faults), as journalled by the client.
    faults: list[dict[str, Any]] = field(default_factory=list)


def _import_litellm() -> Any:
    os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")
    import litellm

    # Its INFO lines flood run logs (Hydra logs INFO); the per-call story is in decisions.jsonl.
    for name in ("LiteLLM", "LiteLLM Router", "LiteLLM Proxy", "httpx", "openai"):
        logging.getLogger(name).setLevel(logging.WARNING)

    litellm.suppress_debug_info = True
    litellm.telemetry = False
    litellm.drop_params = True  # providers that do not know "seed" etc. ignore it instead of failing
    return litellm


def _is_transient(litellm: Any, error: Exception) -> bool:
    transient = tuple(
        getattr(litellm, n)
        for n in (
            "RateLimitError",
            "Timeout",
            "APIConnectionError",
            "InternalServerError",
            "ServiceUnavailableError",
            "BadGatewayError",
        )
        if isinstance(getattr(litellm, n, None), type)
    )
    if isinstance(error, transient):
        return True
    status = getattr(error, "status_code", None)
    if isinstance(status, int):
        return status == 429 or status >= 500 or status == 408
    return isinstance(error, (TimeoutError, ConnectionError))


#: litellm's classes for requests the provider rejected: retrying cannot help.
_REJECTED_CLASSES = (
    "AuthenticationError",
    "PermissionDeniedError",
    "NotFoundError",
    "BadRequestError",  # also ContextWindowExceededError, ContentPolicyViolationError, no provider
    "UnprocessableEntityError",
)
#: The same by HTTP status, for errors litellm does not map onto one of those classes.
_REJECTED_STATUS = {400: "bad request", 401: "authentication", 403: "permission", 404: "not found",
                    422: "invalid request"}


def _rejection(litellm: Any, error: Exception) -> str | None:
    """What kind of rejection ``error`` is ("authentication", "not found", ...), or None if it is
    not one (transient faults and anything unrecognised keep the retry-then-fallback path)."""
    if _is_transient(litellm, error):
        return None
    status = getattr(error, "status_code", None)
    if isinstance(status, int) and status in _REJECTED_STATUS:
        return _REJECTED_STATUS[status]
    for name in _REJECTED_CLASSES:
        cls = getattr(litellm, name, None)
        if isinstance(cls, type) and isinstance(error, cls):
            return {
                "AuthenticationError": "authentication",
                "PermissionDeniedError": "permission",
                "NotFoundError": "not found",
            }.get(name, "bad request")
    return None


#: What to check, per kind of rejection (the message must name the fix, not just the failure).
_REJECTION_HINTS = {
    "authentication": "check the API key in the variable named by llm.api_key_env",
    "permission": "the API key has no access to this model; check llm.model and the key",
    "not found": "check llm.model (and llm.provider, llm.api_base)",
    "bad request": "check llm.model, llm.provider and the request settings (llm.max_tokens, llm.extra_body)",
}
_REJECTION_HINTS["invalid request"] = _REJECTION_HINTS["bad request"]


def _scrub(text: str, api_key: str | None) -> str:
    """``text`` without the key (before any truncation, which could leave a prefix of it)."""
    return text.replace(api_key, "***") if api_key and len(api_key) >= 4 else text


def _first_line(text: str, limit: int = 300) -> str:
    line = next((ln.strip() for ln in str(text).splitlines() if ln.strip()), "")
    return line if len(line) <= limit else line[: limit - 3] + "..."


def _atomic_write_json(path: Path, payload: dict[str, Any]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".json", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(payload, f, ensure_ascii=False, indent=1)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


class LLMClient:
    """Chat completions for one configured model; thread-safe.

    ``total_usage`` accumulates every call made through this client (cache hits included, counted
    in ``cached_calls``). ``sleep`` is injectable so that tests of the backoff need not wait.
    """

    def __init__(
        self, config: LLMConfig, *, sleep: Any = time.sleep, cache_namespace: str | None = None
    ) -> None:
        if not config.model:
            raise ConfigError(
                "llm: LLMClient needs a model (use make_llm, which returns None for model: null)"
            )
        if config.cache_mode not in ("readwrite", "replay"):
            raise ConfigError(f"llm.cache_mode: expected 'readwrite' or 'replay', got '{config.cache_mode}'")
        if config.cache_mode == "replay" and not config.cache_dir:
            raise ConfigError("llm.cache_mode: 'replay' needs llm.cache_dir (the recorded responses)")
        if config.concurrency < 1:
            raise ConfigError(f"llm.concurrency: must be at least 1, got {config.concurrency}")
        self.config = config
        # What identifies the server in cache keys: the api_base, unless that changes from run to
        # run (a local server on a free port), in which case make_llm names the model file instead.
        self.cache_namespace = cache_namespace or config.api_base
        self._sleep = sleep
        self._semaphore = threading.BoundedSemaphore(config.concurrency)
        self._lock = threading.Lock()
        self.total_usage = LLMUsage()
        self._closers: list[Any] = []
        self._faults: list[dict[str, Any]] = []
        #: Failed attempts over the client's life (each also journalled for :meth:`drain_faults`).
        self.fault_count = 0

    # -- properties ------------------------------------------------------------------------------
    @property
    def model(self) -> str:
        return str(self.config.model)

    @property
    def family(self) -> str:
        return self.config.family or "default"

    @property
    def supports_grammar(self) -> bool:
        return bool(self.config.grammar)

    def where(self) -> str:
        """``model at api_base``: how errors name the model."""
        return f"{self.config.route} at {self.config.api_base or 'the provider default endpoint'}"

    # -- the call --------------------------------------------------------------------------------
    def complete(
        self, messages: list[dict[str, Any]], *, grammar: str | None = None, **params: Any
    ) -> LLMResponse:
        """One chat completion. ``params`` override the config's sampling settings
        (temperature, max_tokens, seed, extra_body, stop, ...). Raises LLMError after the retries
        of transient faults, LLMRejectedError (no retry) when the provider rejects the request.

        A cache hit reports the token counts and the latency recorded with the response (cost 0,
        ``cached_calls`` 1)."""
        request = self._request_params(grammar, params)
        key = self._cache_key(messages, request)
        cached = self._cache_read(key)
        if cached is not None:
            usage = LLMUsage(
                calls=1,
                prompt_tokens=int(cached.get("prompt_tokens", 0)),
                completion_tokens=int(cached.get("completion_tokens", 0)),
                cost_usd=0.0,
                # The latency recorded with the response: a replay charges the mission clock as the
                # original run did (entries written before it was recorded replay as 0).
                latency_s=float(cached.get("latency_s", 0.0) or 0.0),
                cached_calls=1,
            )
            self._account(usage)
            return LLMResponse(text=cached["text"], usage=usage, cached=True, model=self.model)
        if self.config.cache_dir and self.config.cache_mode == "replay":
            raise LLMError(
                f"LLM {self.where()}: no cached reply for this request in {self.config.cache_dir} (replay mode)"
            )

        started = time.perf_counter()
        faults: list[dict[str, Any]] = []
        try:
            response = self._call_with_retries(messages, request, faults, started)
            text, usage = self._read_response(response, time.perf_counter() - started)
        except (LLMError, LLMRejectedError) as e:
            # The time lost is real mission time: account it (calls=0, no completion was obtained).
            lost = LLMUsage(latency_s=time.perf_counter() - started)
            if not faults:
                faults.append(self._fault(len(faults) + 1, e, started, retried=False))
            self._account(lost)
            self._journal(faults, gave_up=str(e))
            e.usage, e.faults = lost, list(faults)
            raise
        self._account(usage)
        self._journal(faults)
        self._cache_write(key, messages, request, text, usage)
        return LLMResponse(text=text, usage=usage, cached=False, model=self.model, faults=faults)

    # -- fault journal ---------------------------------------------------------------------------
    def _fault(self, attempt: int, error: Exception, started: float, retried: bool,
               backoff_s: float = 0.0, api_key: str | None = None) -> dict[str, Any]:
        detail = _first_line(_scrub(str(error), api_key), 200)
        return {
            "event": "fault",
            "attempt": attempt,
            "error": type(error).__name__,
            "detail": detail,
            "elapsed_s": round(time.perf_counter() - started, 3),
            "retried": retried,
            "backoff_s": round(backoff_s, 3),
        }

    def _journal(self, faults: list[dict[str, Any]], gave_up: str | None = None) -> None:
        events = list(faults)
        if gave_up is not None:
            events.append({"event": "gave_up", "attempts": len(faults), "error": _first_line(gave_up, 300)})
        if events:
            with self._lock:
                self._faults.extend(events)
                self.fault_count += len(faults)

    def drain_faults(self) -> list[dict[str, Any]]:
        """Fault events (failed attempts, and "gave_up" when a call raised) since the last drain.

        Callers that write decision records drain this so that every fault of every LLM call of
        the run (questions, labels, selection, memory) ends up in the decision log.
        """
        with self._lock:
            events, self._faults = self._faults, []
        return events

    def _request_params(self, grammar: str | None, params: dict[str, Any]) -> dict[str, Any]:
        cfg = self.config
        request: dict[str, Any] = {"temperature": cfg.temperature, "max_tokens": cfg.max_tokens}
        if cfg.seed is not None:
            request["seed"] = cfg.seed
        extra_body = dict(cfg.extra_body or {})
        extra_body.update(params.pop("extra_body", None) or {})
        if grammar is not None:
            extra_body["grammar"] = grammar
        request.update(params)
        if extra_body:
            request["extra_body"] = extra_body
        return request

    def _api_key(self) -> str | None:
        name = self.config.api_key_env
        if name:
            key = os.environ.get(name)
            if not key:
                raise LLMRejectedError(
                    f"LLM {self.where()}: environment variable {name} (llm.api_key_env) is not set"
                )
            return key
        if self.config.provider == "openai" and self.config.api_base:
            return "no-key"  # local OpenAI-compatible servers need none, but the client insists on one
        return None

    def _call_with_retries(
        self,
        messages: list[dict[str, Any]],
        request: dict[str, Any],
        faults: list[dict[str, Any]],
        started: float,
    ) -> Any:
        litellm = _import_litellm()
        api_key = self._api_key()
        kwargs: dict[str, Any] = {
            "model": self.config.route,
            "messages": messages,
            "timeout": self.config.timeout_s,
            "num_retries": 0,  # retries are ours, so that they are counted and backed off uniformly
            "max_retries": 0,
            **request,
        }
        if self.config.api_base:
            kwargs["api_base"] = self.config.api_base
        if api_key is not None:
            kwargs["api_key"] = api_key
        attempts = max(0, int(self.config.retries)) + 1
        last: Exception | None = None
        made = 0
        for attempt in range(attempts):
            made += 1
            try:
                with self._semaphore:
                    response = litellm.completion(**kwargs)
                choices = getattr(response, "choices", None)
                if not choices:  # e.g. a truncated or foreign body the client parsed into nothing
                    raise LLMError(f"LLM {self.where()}: the response has no choices")
                return response
            except Exception as e:  # litellm maps provider errors onto its own exception classes
                last = e
                rejection = _rejection(litellm, e)
                if rejection is not None:
                    faults.append(self._fault(made, e, started, retried=False, api_key=api_key))
                    detail = _first_line(_scrub(str(e), api_key))
                    raise LLMRejectedError(
                        f"LLM {self.where()} rejected the request ({rejection}: {type(e).__name__}: "
                        f"{detail}); {_REJECTION_HINTS[rejection]}"
                    ) from None
                retry = (_is_transient(litellm, e) or isinstance(e, LLMError)) and attempt < attempts - 1
                delay = self.config.backoff_s * (2**attempt) if retry else 0.0
                faults.append(self._fault(made, e, started, retried=retry, backoff_s=delay, api_key=api_key))
                if not retry:
                    break
                self._sleep(delay)
        assert last is not None
        detail = _first_line(_scrub(str(last), api_key))
        tries = "attempt" if made == 1 else "attempts"
        raise LLMError(
            f"LLM {self.where()} failed after {made} {tries}: {type(last).__name__}: {detail}"
        ) from None

    def _read_response(self, response: Any, latency: float) -> tuple[str, LLMUsage]:
        try:
            choice = response.choices[0]
            text = choice.message.content or ""
        except (AttributeError, IndexError, KeyError, TypeError):
            raise LLMError(f"LLM {self.where()}: the response has no message content") from None
        raw_usage = getattr(response, "usage", None)
        prompt_tokens = int(getattr(raw_usage, "prompt_tokens", 0) or 0)
        completion_tokens = int(getattr(raw_usage, "completion_tokens", 0) or 0)
        return text, LLMUsage(
            calls=1,
            prompt_tokens=prompt_tokens,
            completion_tokens=completion_tokens,
            cost_usd=self._cost(response),
            latency_s=latency,
        )

    def _cost(self, response: Any) -> float:
        """Cost from litellm's price list; 0 for models it does not know (local ones)."""
        try:
            cost = _import_litellm().completion_cost(completion_response=response)
            return float(cost) if cost else 0.0
        except Exception:
            return 0.0

    def _account(self, usage: LLMUsage) -> None:
        with self._lock:
            self.total_usage.add(usage)

    # -- cache -----------------------------------------------------------------------------------
    def _cache_key(self, messages: list[dict[str, Any]], request: dict[str, Any]) -> str:
        material = {
            "v": CACHE_VERSION,
            "model": self.config.route,
            "api_base": self.cache_namespace,
            "messages": messages,
            "params": request,
        }
        blob = json.dumps(material, sort_keys=True, ensure_ascii=False, default=str)
        return hashlib.sha256(blob.encode("utf-8")).hexdigest()

    def _cache_path(self, key: str) -> Path | None:
        if not self.config.cache_dir:
            return None
        return Path(self.config.cache_dir).expanduser() / key[:2] / f"{key}.json"

    def _cache_read(self, key: str) -> dict[str, Any] | None:
        path = self._cache_path(key)
        if path is None or not path.is_file():
            return None
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError):
            return None  # a torn or foreign file is a miss, and is rewritten on the next call
        if data.get("key") != key or not isinstance(data.get("text"), str):
            return None
        return data

    def _cache_write(
        self, key: str, messages: list[dict[str, Any]], request: dict[str, Any], text: str, usage: LLMUsage
    ) -> None:
        path = self._cache_path(key)
        if path is None:
            return
        payload = {
            "key": key,
            "version": CACHE_VERSION,
            "model": self.config.route,
            "api_base": self.config.api_base,
            "params": request,
            "messages": messages,
            "text": text,
            "prompt_tokens": usage.prompt_tokens,
            "completion_tokens": usage.completion_tokens,
            "cost_usd": usage.cost_usd,
            # Wall time of the call that produced the reply (retries and backoff included).
            "latency_s": usage.latency_s,
            "created": time.time(),
        }
        try:
            _atomic_write_json(path, json.loads(json.dumps(payload, default=str)))
        except OSError as e:
            raise LLMError(f"LLM {self.where()}: cannot write the response cache {path}: {e}") from None

    # -- lifecycle -------------------------------------------------------------------------------
    def add_closer(self, closer: Any) -> None:
        """Register a callable run by :meth:`close` (e.g. stopping a local server)."""
        self._closers.append(closer)

    def close(self) -> None:
        while self._closers:
            closer = self._closers.pop()
            try:
                closer()
            except Exception:
                pass

    def __enter__(self) -> "LLMClient":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def make_llm(config: Any) -> LLMClient | None:
    """The client for ``config`` (an LLMConfig, dict or ``cfg.llm``), or None when model is null.

    ``server: llama_cpp`` starts a local llama.cpp server first (see
    :mod:`cogexplore.core.local_llm`); closing the client stops it.
    """
    if config is None:
        return None
    cfg = LLMConfig.from_mapping(config)
    if not cfg.model:
        return None
    if cfg.server is None:
        return LLMClient(cfg)
    if cfg.server != "llama_cpp":
        raise ConfigError(f"llm.server: unknown local server '{cfg.server}' (expected null or 'llama_cpp')")
    from cogexplore.core.local_llm import LocalLLMServer

    server = LocalLLMServer(
        model_path=cfg.model_path,
        threads=cfg.server_threads,
        ctx_size=cfg.server_ctx,
        start_timeout_s=cfg.server_start_timeout_s,
        extra_args=list(cfg.server_args),
    )
    server.start()
    cfg = dataclasses.replace(cfg, api_base=server.url, provider=cfg.provider or "openai", server=None)
    client = LLMClient(
        cfg, cache_namespace=f"llama_cpp:{server.model_path.name if server.model_path else '?'}"
    )
    client.add_closer(server.stop)
    return client


def usage_to_dict(usage: LLMUsage) -> dict[str, Any]:
    d = dataclasses.asdict(usage)
    d["cost_usd"] = round(d["cost_usd"], 6)
    d["latency_s"] = round(d["latency_s"], 3)
    return d


__all__ = ["LLMClient", "LLMConfig", "LLMRejectedError", "LLMResponse", "make_llm", "usage_to_dict"]
