"""Each injected fault kind on its own: the LLM client retries, journals and charges transport
faults; the selector records unusable replies and falls back (quick, no episode)."""

from __future__ import annotations

import dataclasses

import pytest

from cogexplore.core.errors import LLMError
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.llm import LLMClient, LLMConfig, make_llm
from cogexplore.core.prompts import PromptLibrary
from cogexplore.core.registry import registry
from cogexplore.testing.contracts import sample_selection_context
from cogexplore.testing.fault_server import CONTENT_FAULTS, TRANSPORT_FAULTS, FaultInjectingLLMServer
from cogexplore.testing.llm_server import ScriptedLLMServer, ScriptedReply

SELECTION = [{"role": "user", "content": "The point I have selected is point number: ...\n1. graph point at x"}]


def client(url: str, **overrides) -> LLMClient:
    cfg = {"model": "m", "provider": "openai", "api_base": url, "retries": 2, "backoff_s": 0.001,
           "timeout_s": 0.25, **overrides}
    return LLMClient(LLMConfig(**cfg))


@pytest.mark.parametrize("kind", TRANSPORT_FAULTS)
def test_transport_fault_is_retried_journalled_and_charged(kind: str) -> None:
    with FaultInjectingLLMServer(faults=[kind], rate=1.0, timeout_s=0.8) as server:
        c = client(server.url)
        with pytest.raises(LLMError) as info:
            c.complete(SELECTION)
        assert server.count(kind) == 3  # the first attempt and two retries
    e = info.value
    assert "3 attempts" in str(e) and "\n" not in str(e)
    assert [f["attempt"] for f in e.faults] == [1, 2, 3] and [f["retried"] for f in e.faults] == [True, True, False]
    # The time lost is accounted (timeouts cost at least the client's timeout each) ...
    assert e.usage.calls == 0 and e.usage.latency_s >= (0.75 if kind == "timeout" else 0.0)
    assert c.total_usage.latency_s == pytest.approx(e.usage.latency_s)
    # ... and journalled for the decision log: three faults, then the give-up.
    events = c.drain_faults()
    assert [ev["event"] for ev in events] == ["fault"] * 3 + ["gave_up"] and c.drain_faults() == []


def test_recovered_faults_are_on_the_response_and_in_its_latency() -> None:
    script = [ScriptedReply(status=503), ScriptedReply(drop=True), "fine"]
    with ScriptedLLMServer(script) as server:
        c = client(server.url, retries=3, backoff_s=0.05)
        response = c.complete(SELECTION)
    assert response.text == "fine" and response.usage.calls == 1
    assert [f["error"] for f in response.faults] == ["ServiceUnavailableError", "InternalServerError"]
    assert response.usage.latency_s >= 0.05 + 0.1  # both backoff waits are part of the call's time
    assert len(c.drain_faults()) == 2


@pytest.mark.parametrize("kind", CONTENT_FAULTS)
def test_unusable_reply_is_recorded_and_falls_back(kind: str) -> None:
    with FaultInjectingLLMServer(faults=[kind], rate=1.0) as server:
        llm = make_llm({"model": "m", "provider": "openai", "api_base": server.url, "retries": 0})
        context = PluginContext(seed=0, llm=llm, prompts=PromptLibrary(include_plugins=False))
        selector = registry.build("selector", {"name": "llm"}, context)
        ctx = sample_selection_context(n=6)
        decision = selector.select(ctx)
        assert server.count(kind) == 2  # the reply and the corrective re-ask
    assert decision.candidate in ctx.candidates
    assert decision.fallback_reason and decision.justification.startswith("Fallback (nearest)")
    assert len(decision.extras["problems"]) == 2 and decision.extras["attempts"] == 2
    assert all(len(r) <= 25_000 for r in decision.extras["replies"])


def test_injection_cannot_pick_a_point_that_was_not_offered() -> None:
    with FaultInjectingLLMServer(faults=["injection"], rate=1.0) as server:
        llm = make_llm({"model": "m", "provider": "openai", "api_base": server.url, "retries": 0})
        context = PluginContext(seed=0, llm=llm, prompts=PromptLibrary(include_plugins=False))
        selector = registry.build("selector", {"name": "llm", "reask": False}, context)
        ctx = sample_selection_context(n=6)
        decision = selector.select(ctx)
    assert decision.extras["parsed_number"] == 4242 and decision.candidate.number != 4242
    assert decision.fallback_reason.startswith("out_of_range")
    assert dataclasses.asdict(decision.usage)["calls"] == 1
