"""memory=window|full|none: what the selector remembers, compressed by the LLM or a template."""

from __future__ import annotations

import dataclasses

import pytest

from cogexplore.core.errors import ConfigError
from cogexplore.core.interfaces import PluginContext
from cogexplore.core.llm import make_llm
from cogexplore.core.prompts import PromptLibrary
from cogexplore.core.registry import registry
from cogexplore.core.types import Candidate, CandidateKind, Decision, Pose
from cogexplore.plugins.memory.window import template_summary
from cogexplore.testing.contracts import MemoryContract, sample_selection_context
from cogexplore.testing.llm_server import ScriptedLLMServer, ScriptedReply


class TestWindowContract(MemoryContract):
    plugin_name = "window"


class TestFullContract(MemoryContract):
    plugin_name = "full"


class TestNoneContract(MemoryContract):
    plugin_name = "none"
    keeps_entries = False


def decision(
    number: int = 2, label: str | None = None, justification: str = "It leads to a new corridor.", **kw
) -> Decision:
    cand = Candidate(
        number,
        CandidateKind.OBJECT if label else CandidateKind.FRONTIER,
        (3.5, -1.25, 0.0),
        label=label,
        distance=4.2,
    )
    return Decision(candidate=cand, justification=justification, **kw)


def record_steps(memory, steps: int) -> None:
    for step in range(steps):
        ctx = dataclasses.replace(
            sample_selection_context(), step=step, time_s=10.0 * step, pose=Pose(step, 0.0)
        )
        memory.record(decision(justification=f"reason {step}"), ctx)


def build(name: str, context: PluginContext | None = None, **config):
    return registry.build("memory", {"name": name, **config}, context or PluginContext())


def test_window_keeps_the_last_n() -> None:
    mem = build("window", length=3)
    record_steps(mem, 5)
    entries = mem.recall()
    assert [e.step for e in entries] == [2, 3, 4]
    assert [e.position[0] for e in entries] == [2.0, 3.0, 4.0]
    assert entries[-1].chosen == (3.5, -1.25, 0.0) and entries[-1].time_s == 40.0
    with pytest.raises(ConfigError, match="length"):
        build("window", length=0)


def test_default_window_is_ten_full_keeps_all_none_keeps_nothing() -> None:
    window, full, none = build("window"), build("full"), build("none")
    for mem in (window, full, none):
        record_steps(mem, 14)
    assert len(window.recall()) == 10 and window.recall()[0].step == 4
    assert [e.step for e in full.recall()] == list(range(14))
    assert none.recall() == [] and none.record(decision(), sample_selection_context()) is None


def test_template_summary_without_llm() -> None:
    ctx = dataclasses.replace(sample_selection_context(), pose=Pose(1.0, 2.0))
    long_reason = "because " + "the corridor continues " * 40
    d = decision(number=7, label="fire extinguisher", justification=long_reason, environment="an office")
    entry = build("window").record(d, ctx)
    s = entry.summary
    assert s.startswith(
        'At (1.00, 2.00, 0.00) I chose object point 7 labelled "fire extinguisher" at (3.50, -1.25, 0.00)'
    )
    assert "Environment: an office." in s and "Reason: because the corridor" in s
    assert len(s) < 500 and s.endswith("...")  # the justification is trimmed
    assert d.extras["memory_entry"] == entry.to_dict()
    fallback = decision(fallback_reason="missing: no number")
    assert "fallback" in template_summary(fallback, ctx)


def llm_context(server: ScriptedLLMServer, **overrides) -> PluginContext:
    llm = make_llm(
        {"model": "scripted", "provider": "openai", "api_base": server.url, "retries": 0, **overrides}
    )
    return PluginContext(llm=llm, prompts=PromptLibrary(include_plugins=False))


def test_llm_compression() -> None:
    note = (
        "I stood in an open office at the start and chose a frontier point to the east because the corridor "
        "there was unexplored and might hold safety equipment."
    )
    with ScriptedLLMServer(note) as server:
        mem = build("window", llm_context(server))
        ctx = dataclasses.replace(sample_selection_context(), step=3, time_s=120.0)
        d = decision(
            raw_reply="The point I have selected is point number: 2. My reasoning is that this point is new."
        )
        entry = mem.record(d, ctx)
        assert entry.summary == note and mem.recall() == [entry]
        (request,) = server.chat_requests
        prompt = request.last_user_text
        assert "point number: 2. My reasoning is that this point is new." in prompt
        assert "At call 4, 120 s after the start" in prompt and "50 to 100 words" in prompt
        assert d.extras["memory_usage"]["calls"] == 1 and mem.usage.completion_tokens > 0
        assert d.usage.calls == 0  # the loop charged the decision before record(): not mutated


def test_llm_compression_is_bounded_and_falls_back() -> None:
    with ScriptedLLMServer("word " * 400) as server:
        mem = build("window", llm_context(server), max_words=60)
        entry = mem.record(decision(), sample_selection_context())
        assert len(entry.summary.split()) == 61 and entry.summary.endswith("...")
        server.set_script(ScriptedReply(status=500, text="down"))
        d = decision()
        entry = mem.record(d, sample_selection_context())
        assert entry.summary.startswith("At (2.00, 2.00, 0.00) I chose frontier point 2")
        assert d.extras["memory_fallback"].startswith("llm_error")
        server.set_script("   ")
        assert mem.record(decision(), sample_selection_context()).summary.startswith("At ")
        server.clear()
        offline = build("full", llm_context(server), use_llm=False)
        offline.record(decision(), sample_selection_context())
        assert server.request_count == 0


INTERRUPT = ("While driving to point 3, the detector reported a fire extinguisher (confidence 0.80) at "
             "(5.0, 8.0, 0.5); the robot interrupted its route and went to it.")


def test_an_interrupt_opens_the_entry_of_the_next_decision() -> None:
    # The paper adds the interrupt to the summary: it must outlive the one prompt that reports it.
    ctx = dataclasses.replace(sample_selection_context(), interrupt=INTERRUPT)
    entry = build("window").record(decision(), ctx)
    assert entry.summary.startswith(INTERRUPT + " At (2.00, 2.00, 0.00) I chose frontier point 2")
    with ScriptedLLMServer("I walked on.") as server:
        compressed = build("full", llm_context(server)).record(decision(), ctx)
    assert compressed.summary == INTERRUPT + " I walked on."
    assert build("window").record(decision(), sample_selection_context()).summary.startswith("At ")
    assert build("none").record(decision(), ctx) is None
