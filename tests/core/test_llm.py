"""The LLM layer against the scripted OpenAI-compatible server on 127.0.0.1."""

from __future__ import annotations

import json
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml

from cogexplore.core.errors import ConfigError, LLMError, LLMRejectedError
from cogexplore.core.llm import LLMClient, LLMConfig, make_llm
from cogexplore.testing.fault_server import FaultInjectingLLMServer
from cogexplore.testing.llm_server import ChatRequest, ScriptedLLMServer, ScriptedReply

CONF_LLM = Path(__file__).resolve().parents[2] / "conf" / "llm"
FAKE_KEY = "sk-fake-0123456789-DO-NOT-LEAK-abcdef"


def client_for(server: ScriptedLLMServer, **overrides) -> LLMClient:
    params = {"model": "scripted", "provider": "openai", "api_base": server.url, "retries": 0, **overrides}
    client = make_llm(params)
    assert client is not None
    return client


def user(text: str) -> list[dict]:
    return [{"role": "user", "content": text}]


@pytest.fixture
def server():
    with ScriptedLLMServer("hello from the script") as s:
        yield s


def test_completion_text_usage_and_request(server: ScriptedLLMServer) -> None:
    client = client_for(server, temperature=0.3, max_tokens=77, seed=4, extra_body={"top_k": 5})
    response = client.complete(user("one two three"), grammar='root ::= "x"')
    assert response.text == "hello from the script"
    assert not response.cached and response.model == "scripted"
    assert response.usage.calls == 1
    assert response.usage.prompt_tokens == 3 and response.usage.completion_tokens == 4
    assert response.usage.cost_usd == 0.0  # unknown model: no price, no crash
    body = server.chat_requests[0].body
    assert body["model"] == "scripted" and body["messages"] == user("one two three")
    assert body["temperature"] == 0.3 and body["max_tokens"] == 77 and body["seed"] == 4
    assert body["top_k"] == 5 and body["grammar"] == 'root ::= "x"'
    assert client.total_usage.calls == 1 and client.total_usage.prompt_tokens == 3


def test_known_model_is_costed(server: ScriptedLLMServer) -> None:
    client = client_for(server, model="gpt-3.5-turbo-0125")
    server.set_script(ScriptedReply(text="ok", usage={"prompt_tokens": 1000, "completion_tokens": 100}))
    response = client.complete(user("price me"))
    assert response.usage.cost_usd > 0


def test_make_llm_none_for_null_model_and_unknown_key_named() -> None:
    assert make_llm(None) is None
    assert make_llm({"model": None}) is None
    assert make_llm(yaml.safe_load((CONF_LLM / "none.yaml").read_text())) is None
    with pytest.raises(ConfigError, match="modle"):
        make_llm({"modle": "gpt-3.5-turbo"})


@pytest.mark.parametrize("name", ["gpt35", "haiku", "openai_compatible", "local"])
def test_shipped_configs_validate_and_hold_no_key(name: str) -> None:
    raw = yaml.safe_load((CONF_LLM / f"{name}.yaml").read_text())
    cfg = LLMConfig.from_mapping(raw)
    assert cfg.model
    text = (CONF_LLM / f"{name}.yaml").read_text()
    assert "sk-" not in text and "api_key:" not in text
    expected_family = {"gpt35": "gpt", "haiku": "claude"}.get(name, "default")
    assert cfg.family == expected_family


def test_retries_transient_errors_with_exponential_backoff(server: ScriptedLLMServer) -> None:
    server.set_script(
        [ScriptedReply(status=429, text="rate limited"), ScriptedReply(status=503, text="busy"), "done"]
    )
    sleeps: list[float] = []
    client = LLMClient(
        LLMConfig(model="scripted", provider="openai", api_base=server.url, retries=3, backoff_s=0.5),
        sleep=sleeps.append,
    )
    assert client.complete(user("x")).text == "done"
    assert server.request_count == 3
    assert sleeps == [0.5, 1.0]


def test_gives_up_after_retries_with_one_line_error(server: ScriptedLLMServer) -> None:
    server.set_script(ScriptedReply(status=500, text="internal\nboom"))
    client = LLMClient(
        LLMConfig(model="scripted", provider="openai", api_base=server.url, retries=2, backoff_s=0.0),
        sleep=lambda s: None,
    )
    with pytest.raises(LLMError) as info:
        client.complete(user("x"))
    msg = str(info.value)
    assert "\n" not in msg and "openai/scripted" in msg and server.url in msg and "3 attempts" in msg
    assert server.request_count == 3


@pytest.mark.parametrize(
    ("fault", "kind", "hint"),
    [
        ("400", "bad request", "llm.max_tokens"),
        ("401", "authentication", "llm.api_key_env"),
        ("403", "permission", "llm.model"),
        ("404", "not found", "llm.model"),
    ],
)
def test_rejections_are_not_retried_and_not_llm_errors(fault: str, kind: str, hint: str) -> None:
    """A rejected request raises LLMRejectedError at once: callers that fall back on LLMError
    (transient faults) must not catch it, so the run stops instead of substituting a fallback."""
    with FaultInjectingLLMServer(faults=[fault], rate=1.0) as server:
        client = client_for(server, retries=3, backoff_s=0.0)
        with pytest.raises(LLMRejectedError) as info:
            client.complete(user("x"))
        assert server.request_count == 1
        url = server.url
    assert not isinstance(info.value, LLMError)
    msg = str(info.value)
    assert "\n" not in msg and f"rejected the request ({kind}" in msg and hint in msg
    assert "openai/scripted" in msg and url in msg
    assert info.value.usage.latency_s > 0 and client.total_usage.calls == 0
    assert [e["event"] for e in client.drain_faults()] == ["fault", "gave_up"]


def test_unknown_model_without_provider_is_a_rejection() -> None:
    """A model name litellm cannot route (a typo in llm.model) fails before any request."""
    client = LLMClient(LLMConfig(model="gpt-3.5-turbo-typo-xyz", retries=3), sleep=lambda s: None)
    with pytest.raises(LLMRejectedError, match="gpt-3.5-turbo-typo-xyz.*bad request"):
        client.complete(user("x"))


def test_other_client_errors_stay_transient_llm_errors(server: ScriptedLLMServer) -> None:
    """A status that is not a rejection (409 here) keeps the recorded-fallback path (not retried)."""
    server.set_script(ScriptedReply(status=409, text="conflict"))
    client = client_for(server, retries=3, backoff_s=0.0)
    with pytest.raises(LLMError, match="1 attempt"):
        client.complete(user("x"))
    assert server.request_count == 1


def test_timeout_and_malformed_body_raise_llm_error(server: ScriptedLLMServer) -> None:
    client = client_for(server, timeout_s=0.3)
    server.set_script(ScriptedReply(text="late", delay_s=1.5))
    t0 = time.perf_counter()
    with pytest.raises(LLMError, match="Timeout"):
        client.complete(user("slow"))
    assert time.perf_counter() - t0 < 1.4
    server.set_script(ScriptedReply(body="this is not json"))
    with pytest.raises(LLMError):
        client.complete(user("garbled"))


def test_connection_refused_names_model_and_base() -> None:
    with ScriptedLLMServer("x") as s:
        url = s.url
    client = LLMClient(
        LLMConfig(model="gone", provider="openai", api_base=url, retries=1, backoff_s=0.0),
        sleep=lambda s: None,
    )
    with pytest.raises(LLMError, match="openai/gone at http://127.0.0.1"):
        client.complete(user("anyone?"))


def test_cache_replays_without_requests(server: ScriptedLLMServer, tmp_path: Path) -> None:
    replies = iter(f"reply {i}" for i in range(100))
    server.set_script(lambda request: next(replies))
    calls = [user("first"), user("second"), [{"role": "system", "content": "s"}, *user("first")]]
    first = client_for(server, cache_dir=str(tmp_path))
    texts1 = [first.complete(m).text for m in calls]
    assert server.request_count == 3 and len(set(texts1)) == 3
    # A new client (as in a rerun) with the same cache directory: zero requests, identical text.
    second = client_for(server, cache_dir=str(tmp_path))
    responses = [second.complete(m) for m in calls]
    assert server.request_count == 3
    assert [r.text for r in responses] == texts1
    assert all(r.cached for r in responses) and second.total_usage.cached_calls == 3
    # Different sampling parameters are a different request.
    second.complete(calls[0], temperature=0.9)
    assert server.request_count == 4
    assert len(list(tmp_path.rglob("*.json"))) == 4
    assert not list(tmp_path.rglob(".tmp-*"))  # atomic writes leave no temporaries


def test_cache_hit_reports_the_recorded_latency(server: ScriptedLLMServer, tmp_path: Path) -> None:
    """A replay charges the clock what the original call cost (retries and backoff included), so
    charge_llm_latency reproduces the original mission time, not a free, instant model."""
    server.set_script([ScriptedReply(status=503, text="busy"), ScriptedReply(text="slow reply", delay_s=0.2)])
    recorder = LLMClient(
        LLMConfig(model="scripted", provider="openai", api_base=server.url, retries=1, backoff_s=0.1,
                  cache_dir=str(tmp_path)),
    )
    original = recorder.complete(user("think"))
    assert original.usage.latency_s >= 0.3  # 503, 0.1 s backoff, 0.2 s answer
    (path,) = list(tmp_path.rglob("*.json"))
    assert json.loads(path.read_text())["latency_s"] == original.usage.latency_s
    replay = client_for(server, cache_dir=str(tmp_path), cache_mode="replay")
    hit = replay.complete(user("think"))
    assert hit.cached and server.request_count == 2
    assert hit.usage.latency_s == original.usage.latency_s
    assert hit.usage.cached_calls == 1 and hit.usage.cost_usd == 0.0
    assert replay.total_usage.latency_s == original.usage.latency_s


def test_replay_mode_misses_are_errors_and_corrupt_files_are_misses(
    server: ScriptedLLMServer, tmp_path: Path
) -> None:
    replay = client_for(server, cache_dir=str(tmp_path), cache_mode="replay")
    with pytest.raises(LLMError, match="replay"):
        replay.complete(user("never recorded"))
    assert server.request_count == 0
    recorder = client_for(server, cache_dir=str(tmp_path))
    recorder.complete(user("recorded"))
    (path,) = list(tmp_path.rglob("*.json"))
    assert replay.complete(user("recorded")).text == "hello from the script"
    path.write_text("{ torn")
    assert recorder.complete(user("recorded")).cached is False
    assert json.loads(path.read_text())["text"] == "hello from the script"


def test_api_key_is_sent_but_never_stored(server: ScriptedLLMServer, tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setenv("COGEXPLORE_TEST_KEY", FAKE_KEY)
    client = client_for(server, api_key_env="COGEXPLORE_TEST_KEY", cache_dir=str(tmp_path))
    client.complete(user("authorised"))
    assert server.chat_requests[0].headers["authorization"] == f"Bearer {FAKE_KEY}"
    for f in tmp_path.rglob("*"):
        if f.is_file():
            assert FAKE_KEY not in f.read_text()
    assert FAKE_KEY not in repr(client.config) and FAKE_KEY not in json.dumps(
        client.config.__dict__, default=str
    )
    # An error message that echoes the key is redacted.
    server.set_script(ScriptedReply(status=401, text=f"Incorrect API key provided: {FAKE_KEY}"))
    with pytest.raises(LLMRejectedError) as info:
        client.complete(user("again"))
    assert FAKE_KEY not in str(info.value)


def test_missing_key_variable_is_named(server: ScriptedLLMServer, monkeypatch) -> None:
    monkeypatch.delenv("COGEXPLORE_NO_SUCH_KEY", raising=False)
    client = client_for(server, api_key_env="COGEXPLORE_NO_SUCH_KEY")
    with pytest.raises(LLMRejectedError, match="COGEXPLORE_NO_SUCH_KEY"):
        client.complete(user("x"))
    assert server.request_count == 0


def test_concurrency_limit(server: ScriptedLLMServer) -> None:
    lock = threading.Lock()
    state = {"now": 0, "max": 0}

    def slow(request: ChatRequest) -> str:
        with lock:
            state["now"] += 1
            state["max"] = max(state["max"], state["now"])
        time.sleep(0.15)
        with lock:
            state["now"] -= 1
        return "ok"

    server.set_script(slow)
    client = client_for(server, concurrency=1)
    client.complete(user("warm up"))  # import litellm outside the timed threads
    threads = [threading.Thread(target=client.complete, args=(user(f"q{i}"),)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert server.request_count == 4 and state["max"] == 1


def test_litellm_is_imported_lazily() -> None:
    code = "import sys, cogexplore.core.llm, cogexplore.core.prompts; print('litellm' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_cache_namespace_survives_a_new_port(tmp_path: Path) -> None:
    """A local server gets a new port every run; its cache entries are keyed by the model file instead."""
    texts = []
    for reply in ("first run", "second run"):
        with ScriptedLLMServer(reply) as s:
            cfg = LLMConfig(
                model="local", provider="openai", api_base=s.url, retries=0, cache_dir=str(tmp_path)
            )
            texts.append(LLMClient(cfg, cache_namespace="llama_cpp:model.gguf").complete(user("same")).text)
            requests = s.request_count
    assert texts == ["first run", "first run"] and requests == 0


def test_bad_cache_settings_are_config_errors(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cache_dir"):
        LLMClient(LLMConfig(model="m", cache_mode="replay"))
    with pytest.raises(ConfigError, match="cache_mode"):
        LLMClient(LLMConfig(model="m", cache_dir=str(tmp_path), cache_mode="sometimes"))
