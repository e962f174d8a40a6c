"""selector=llm against the scripted OpenAI-compatible server on 127.0.0.1."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import numpy as np
import pytest

from cogexplore.core.errors import ConfigError, LLMRejectedError
from cogexplore.core.interfaces import PluginContext, SelectionContext
from cogexplore.core.llm import make_llm
from cogexplore.core.prompts import PromptLibrary
from cogexplore.core.registry import registry
from cogexplore.core.types import Candidate, CandidateKind, Decision, Description, MemoryEntry, Pose
from cogexplore.plugins.selector.form_parser import FORM_PREFIX
from cogexplore.testing import doubles
from cogexplore.testing.contracts import SelectorContract, sample_selection_context
from cogexplore.testing.fault_server import FaultInjectingLLMServer
from cogexplore.testing.llm_server import ChatRequest, ScriptedLLMServer, ScriptedReply

FAKE_KEY = "sk-fake-selector-key-9f8e7d6c5b4a-NEVER-STORED"


def form(
    n: object, env: str = "an office with rows of desks", reason: str = "opens onto an unexplored corridor"
) -> str:
    return (
        f"{FORM_PREFIX}{n}. I am selecting this point because I believe it makes strategic sense to get me "
        f'closer to solving my navigation task "Find the fire extinguisher". My environment can be described '
        f"as {env}. My reasoning is that this point {reason}."
    )


def make_context(server: ScriptedLLMServer | None, **llm_overrides) -> PluginContext:
    llm = None
    if server is not None:
        llm = make_llm(
            {"model": "scripted", "provider": "openai", "api_base": server.url, "retries": 0, **llm_overrides}
        )
    return PluginContext(seed=0, llm=llm, prompts=PromptLibrary(include_plugins=False))


def build(context: PluginContext, **config) -> object:
    return registry.build("selector", {"name": "llm", **config}, context)


def selection_context(**changes) -> SelectionContext:
    ctx = sample_selection_context(n=6)
    objects = Candidate(
        7, CandidateKind.OBJECT, (4.0, 4.5, 0.8), label="fire extinguisher", confidence=0.31, distance=3.2
    )
    ctx.candidates = [*ctx.candidates, objects]
    ctx.memory = [
        MemoryEntry(0, 10.0, (0.0, 0.0, 0.0), (2.0, 2.0, 0.0), "Started in a hallway and went east.")
    ]
    ctx.step = 1
    ctx.time_s = 55.0
    ctx.interrupt = "The robot saw a fire extinguisher on the way and went to it, but it was a red bin."
    return dataclasses.replace(ctx, **changes)


@pytest.fixture
def server():
    with ScriptedLLMServer(form(3)) as s:
        yield s


# -- contract ------------------------------------------------------------------------------------
class TestLLMSelectorWithScriptedModel(SelectorContract):
    plugin_name = "llm"

    @pytest.fixture(autouse=True)
    def _server(self):
        with ScriptedLLMServer(form(1)) as s:
            self.server = s
            yield

    def make_plugin(self, seed: int = 0):
        context = make_context(self.server)
        context.seed = seed
        return build(context)


# -- decisions -----------------------------------------------------------------------------------
def test_decision_carries_everything(server: ScriptedLLMServer) -> None:
    sel = build(make_context(server))
    ctx = selection_context()
    d = sel.select(ctx)
    assert isinstance(d, Decision) and d.candidate is ctx.candidates[2] and d.choice == 3
    assert d.fallback_reason is None
    assert d.raw_reply == form(3)
    assert d.justification == "opens onto an unexplored corridor."
    assert d.environment == "an office with rows of desks"
    assert d.template == "explore.j2" and d.prompt and len(d.prompt_hash) == 64
    assert d.usage.calls == 1 and d.usage.prompt_tokens > 500 and d.usage.completion_tokens > 10
    assert d.extras["memory"] == [m.to_dict() for m in ctx.memory]
    assert d.extras["parsed_number"] == 3 and d.extras["attempts"] == 1
    # The prompt the server received is the one recorded, and holds the context.
    (request,) = server.chat_requests
    assert request.messages == [{"role": "user", "content": d.prompt}]
    for piece in (
        ctx.task.query,
        "55.0 seconds",
        "(2.00, 2.00, 0.00)",
        "An office with desks.",
        '7. object point "fire extinguisher" (confidence 0.31)',
        "Started in a hallway and went east.",
        ctx.interrupt,
        "navigation task 1 times before",
        ", new\n",
    ):
        assert piece in d.prompt, piece


def test_malformed_reply_gets_one_corrective_reask(server: ScriptedLLMServer) -> None:
    server.set_script(["Let me think about where to go... somewhere nice.", form(5)])
    d = build(make_context(server)).select(selection_context())
    assert d.choice == 5 and d.fallback_reason is None
    assert d.extras["recovered_from"].startswith("missing")
    assert d.usage.calls == 2 and server.request_count == 2
    second = server.chat_requests[1].messages
    assert [m["role"] for m in second] == ["user", "assistant", "user"]
    assert second[1]["content"] == "Let me think about where to go... somewhere nice."
    assert "could not be used" in second[2]["content"] and "1, 2, 3, 4, 5, 6, 7" in second[2]["content"]


@pytest.mark.parametrize(
    "replies, problem",
    [
        ([form(42), form(0)], "out_of_range"),
        (["", "  "], "empty"),
        (["I'm sorry, I cannot help with that.", "I cannot select a point."], "refusal"),
        (["\u202e\x00😀 " * 500, "point number: [the best one]"], "missing"),
    ],
)
def test_twice_unusable_falls_back_to_nearest(
    server: ScriptedLLMServer, replies: list[str], problem: str
) -> None:
    server.set_script(replies)
    ctx = selection_context()
    d = build(make_context(server)).select(ctx)
    assert server.request_count == 2 and d.usage.calls == 2
    assert d.fallback_reason is not None and d.fallback_reason.startswith(problem)
    assert "; then " in d.fallback_reason
    expected = min(
        (c for c in ctx.candidates if c.new or c.kind == CandidateKind.FRONTIER), key=lambda c: c.distance
    )
    assert d.candidate == expected
    assert "Fallback (nearest)" in d.justification and d.raw_reply == replies[-1]


def test_reask_can_be_disabled(server: ScriptedLLMServer) -> None:
    server.set_script("no number here")
    d = build(make_context(server), reask=False).select(selection_context())
    assert server.request_count == 1 and d.fallback_reason.startswith("missing")


def test_llm_failure_is_a_recorded_fallback(server: ScriptedLLMServer) -> None:
    server.set_script(ScriptedReply(status=500, text="overloaded"))
    d = build(make_context(server)).select(selection_context())
    assert d.fallback_reason.startswith("llm_error:") and "openai/scripted" in d.fallback_reason
    assert d.raw_reply is None and d.candidate in selection_context().candidates


def test_no_llm_refuses_to_start() -> None:
    """Without a model every decision would be a nearest-frontier fallback reported as 'llm'."""
    with pytest.raises(ConfigError) as info:
        build(make_context(None))
    msg = str(info.value)
    assert msg.startswith("selector=llm needs a model: add llm=gpt35|haiku|local|openai_compatible")
    assert "\n" not in msg


@pytest.mark.parametrize("fault", ["400", "401", "403", "404"])
def test_rejected_request_aborts_instead_of_falling_back(fault: str) -> None:
    with FaultInjectingLLMServer(faults=[fault], rate=1.0) as s:
        sel = build(make_context(s, retries=3))
        with pytest.raises(LLMRejectedError, match="rejected the request"):
            sel.select(selection_context())
        assert s.request_count == 1


def test_record_info_names_the_model(server: ScriptedLLMServer) -> None:
    assert build(make_context(server)).record_info() == {"llm_model": "openai/scripted"}


def test_random_fallback_is_seeded(server: ScriptedLLMServer) -> None:
    server.set_script("nothing")
    picks = {
        build(make_context(server), fallback="random", reask=False).select(selection_context()).choice
        for _ in range(3)
    }
    assert len(picks) == 1
    with pytest.raises(ConfigError, match="fallback"):
        build(make_context(server), fallback="farthest")


def test_fallback_skips_points_at_the_robot() -> None:
    pose = Pose(1.0, 1.0)
    cands = [
        Candidate(1, CandidateKind.FRONTIER, (1.0, 1.1, 0.0), new=True, distance=0.1),
        Candidate(2, CandidateKind.GRAPH, (2.0, 1.0, 0.0), distance=1.0),
        Candidate(3, CandidateKind.FRONTIER, (5.0, 1.0, 0.0), distance=4.0),
    ]
    ctx = dataclasses.replace(sample_selection_context(), pose=pose, candidates=cands)
    with ScriptedLLMServer("no usable reply") as s:
        assert build(make_context(s), reask=False).select(ctx).choice == 3


def test_recent_choice_guard(server: ScriptedLLMServer) -> None:
    ctx = selection_context()
    revisit = ctx.candidates[1]
    ctx.memory = [MemoryEntry(0, 10.0, (0.0, 0.0, 0.0), revisit.xyz, "Went there already.")]
    server.set_script([form(revisit.number), form(4)])
    # Off by default (faithful to the paper): the revisit is accepted.
    assert build(make_context(server)).select(ctx).choice == revisit.number
    server.set_script([form(revisit.number), form(4)])
    server.clear()
    d = build(make_context(server), avoid_recent_radius_m=0.5).select(ctx)
    assert d.choice == 4 and d.extras["recovered_from"].startswith("too_close_to_recent")
    assert "closer than 0.5 m" in server.chat_requests[1].messages[2]["content"]


def test_family_additions_reach_the_model(server: ScriptedLLMServer) -> None:
    d = build(make_context(server, family="claude")).select(selection_context())
    assert d.template == "families/claude/explore.j2"
    assert "Whenever new points are available, choose them first." in server.chat_requests[0].prompt_text


def test_grammar_restricts_the_number_for_grammar_servers(server: ScriptedLLMServer) -> None:
    build(make_context(server, grammar=True)).select(selection_context())
    grammar = server.chat_requests[0].body["grammar"]
    number_rule = next(line for line in grammar.splitlines() if line.startswith("number ::="))
    assert sorted(int(n) for n in re.findall(r'"(\d+)"', number_rule)) == [1, 2, 3, 4, 5, 6, 7]
    server.clear()
    build(make_context(server)).select(selection_context())
    assert "grammar" not in server.chat_requests[0].body


def test_no_api_key_in_decision_records_or_cache(
    server: ScriptedLLMServer, tmp_path: Path, monkeypatch
) -> None:
    monkeypatch.setenv("COGEXPLORE_TEST_SELECTOR_KEY", FAKE_KEY)
    server.set_script(["garbage", form(2)])
    context = make_context(server, api_key_env="COGEXPLORE_TEST_SELECTOR_KEY", cache_dir=str(tmp_path))
    sel = build(context)
    mem = registry.build("memory", {"name": "window"}, context)
    ctx = selection_context()
    d = sel.select(ctx)
    mem.record(d, ctx)
    assert server.chat_requests[0].headers["authorization"].endswith(FAKE_KEY)  # it was used...
    record = json.dumps(
        dataclasses.asdict(d), default=lambda o: o.tolist() if isinstance(o, np.ndarray) else str(o)
    )
    assert FAKE_KEY not in record  # ...but is not in the decision
    files = [f for f in tmp_path.rglob("*") if f.is_file()]
    assert files and all(FAKE_KEY not in f.read_text() for f in files)


def test_replayed_decisions_are_identical(server: ScriptedLLMServer, tmp_path: Path) -> None:
    replies = iter([form(2), form(6), form(4)])
    server.set_script(lambda request: next(replies))
    ctx1 = selection_context()
    ctx2 = selection_context(step=2, time_s=99.0)
    first = build(make_context(server, cache_dir=str(tmp_path)))
    a = [first.select(ctx1), first.select(ctx2)]
    assert server.request_count == 2
    second = build(make_context(server, cache_dir=str(tmp_path)))
    b = [second.select(ctx1), second.select(ctx2)]
    assert server.request_count == 2  # replayed from the cache: zero new requests
    assert [d.choice for d in a] == [d.choice for d in b] == [2, 6]
    assert [d.raw_reply for d in a] == [d.raw_reply for d in b]
    assert all(d.usage.cached_calls == 1 for d in b)


def test_object_point_and_description_none() -> None:
    with ScriptedLLMServer(form(7)) as s:
        d = build(make_context(s)).select(selection_context(description=None, interrupt=None))
        assert d.candidate.kind == CandidateKind.OBJECT and d.candidate.label == "fire extinguisher"
        assert "No description of the surroundings" in s.chat_requests[0].prompt_text


def test_scripted_server_callable_sees_the_request() -> None:
    seen: list[ChatRequest] = []

    def script(request: ChatRequest) -> str:
        seen.append(request)
        numbers = re.findall(r"^(\d+)\. ", request.last_user_text, flags=re.M)
        return form(numbers[-1])  # the last point of the list

    with ScriptedLLMServer(script) as s:
        d = build(make_context(s)).select(selection_context())
    assert d.choice == 7 and len(seen) == 1


def test_empty_candidates_is_an_error(server: ScriptedLLMServer) -> None:
    with pytest.raises(ValueError):
        build(make_context(server)).select(selection_context(candidates=[]))


def test_uses_fake_mapper_only_as_data(server: ScriptedLLMServer) -> None:
    # The selector reasons over text; the mapper in the context is just carried along.
    ctx = selection_context(mapper=doubles.KnownMapMapper(), description=Description(text="A lab."))
    assert build(make_context(server)).select(ctx).candidate in ctx.candidates
