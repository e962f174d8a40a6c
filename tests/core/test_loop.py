"""The exploration loop, driven end to end with the exact test doubles."""

from __future__ import annotations

import re

import numpy as np
import pytest

from cogexplore.core.errors import PluginError
from cogexplore.core.interfaces import CandidateGenerator, PluginContext, Selector
from cogexplore.core.loop import run_episode
from cogexplore.core.pipeline import LoopConfig, Pipeline, build_pipeline
from cogexplore.core.prompts import PromptLibrary
from cogexplore.core.types import Candidate, CandidateKind, Decision, LLMUsage
from cogexplore.testing.doubles import (
    DEFAULT_TASK,
    FixedDescriber,
    GridFrontierCandidates,
    GridWorldEnv,
    KnownMapMapper,
    PlantedDetector,
    ScriptedLLMClient,
    double_config,
    double_registry,
)


def run(reg=None, time_limit_s=2700.0, loop=None, charge=False, **cfg):
    reg = reg or double_registry()
    pipeline = build_pipeline(double_config(**cfg), registry=reg)
    seen = []
    ep = run_episode(pipeline, DEFAULT_TASK, time_limit_s=time_limit_s, loop=loop, charge_llm_latency=charge,
                     on_decision=seen.append)
    return ep, seen


def test_episode_succeeds_and_scores_itself():
    ep, seen = run()
    r = ep.result
    assert r.success and not r.timeout and r.failure_cause is None
    assert r.decisions == len(ep.decisions) == len(seen) > 0
    # The robot drives at 1 m/s in the double, so simulated time equals the distance driven.
    assert r.sim_time_s == pytest.approx(r.path_length_m)
    traj = np.array(r.trajectory)
    chords = np.linalg.norm(np.diff(traj[:, :2], axis=0), axis=1).sum()
    # The trajectory is sampled once per sensing chunk, so its chords may only cut corners.
    assert chords <= r.path_length_m + 1e-9 and r.path_length_m <= 1.05 * chords
    assert 0 < r.spl <= 1 and r.spl == pytest.approx(r.direct_path_m / r.path_length_m)
    assert r.final_distance_m == 0.0


def test_target_detection_interrupts_and_ends_at_the_target():
    ep, _ = run()
    interrupting = [d for d in ep.decisions if any(e["event"] == "interrupt" for e in d["events"])]
    assert interrupting and interrupting[-1] is ep.decisions[-1]
    (event,) = [e for e in interrupting[-1]["events"] if e["event"] == "interrupt"]
    assert event["track"]["label"] == "fire extinguisher" and ep.result.success


def scripted_answer(text: str) -> str:
    """The scripted model: goal-first labels, a one-line memory note, the farthest frontier point."""
    if "Return nothing except the list" in text:
        return '["fire extinguisher", "door"]'
    if "Summarise this step" in text:
        return "I went on exploring the first room."
    points = re.findall(r"^(\d+)\. frontier point.* distance ([\d.]+) m", text, flags=re.M)
    number = max(points, key=lambda p: float(p[1]))[0]
    return (f"The point I have selected is point number: {number}. My environment can be described as an "
            "office. My reasoning is that it is far.")


def llm_pipeline(detector) -> Pipeline:
    """The doubles, with the real LLM selector and window memory over a scripted in-process model."""
    from cogexplore.plugins.memory.window import WindowMemory
    from cogexplore.plugins.selector.llm import LLMSelector

    ctx = PluginContext(seed=0, llm=ScriptedLLMClient(scripted_answer), prompts=PromptLibrary())
    return Pipeline(env=GridWorldEnv(context=ctx), mapper=KnownMapMapper(context=ctx),
                    candidates=GridFrontierCandidates(context=ctx), detector=detector(context=ctx),
                    describer=FixedDescriber(context=ctx), selector=LLMSelector(context=ctx),
                    memory=WindowMemory(context=ctx), context=ctx, names={"selector": "llm"})


def test_an_interrupt_is_in_the_next_prompt_and_stays_in_the_memory():
    # A false positive of the target at (5, 8): the robot leaves its route for it, finds nothing
    # and decides again, so the next prompts show what they say about the interrupt.
    ep = run_episode(llm_pipeline(PlantedDetector), DEFAULT_TASK, loop=LoopConfig(max_decisions=4))
    k = next(i for i, d in enumerate(ep.decisions) if any(e["event"] == "interrupt" for e in d["events"]))
    assert k + 2 < len(ep.decisions) and not ep.result.success
    text = ep.decisions[k + 1]["interrupt"]
    assert text == (f"While driving to point {ep.decisions[k]['choice']}, the detector reported a fire "
                    "extinguisher (confidence 0.90) at (5.0, 8.0, 0.5); the robot interrupted its route and "
                    "went to it.")
    nxt, after = ep.decisions[k + 1], ep.decisions[k + 2]
    # The next prompt tells the model; its memory does not hold it yet.
    assert nxt["prompt"].count(text) == 1 and all(text not in m["summary"] for m in nxt["memory"])
    # That decision's memory entry opens with it (the paper adds the interrupt to the summary) ...
    assert nxt["memory_entry"]["summary"] == f"{text} I went on exploring the first room."
    # ... so the decision after it still reads it, from the memory, and no longer as an interrupt.
    assert after["interrupt"] is None
    assert [m["summary"] for m in after["memory"]][-1] == nxt["memory_entry"]["summary"]
    memory_part = after["prompt"].split("Here is a summary of what you did")[1]
    assert after["prompt"].count(text) == 1 and text in memory_part


def test_decision_records_carry_what_a_reader_needs():
    ep, _ = run()
    d = ep.decisions[0]
    for key in ("step", "time_s", "pose", "candidates", "choice", "chosen", "justification", "description",
                "memory", "usage", "fallback_reason", "events", "labels", "objects", "regret_m"):
        assert key in d
    assert d["chosen"]["number"] == d["choice"]
    assert ep.decisions[1]["memory"], "the memory window is shown to the next decision"


def test_time_limit_ends_the_episode_as_timeout():
    ep, _ = run(time_limit_s=5.0)
    r = ep.result
    assert not r.success and r.timeout
    assert r.failure_cause.startswith("timeout")
    assert 5.0 <= r.sim_time_s < 7.0  # stops within one sensing chunk past the limit


def test_decision_cap():
    ep, _ = run(loop=LoopConfig(max_decisions=1))
    assert ep.result.decisions == 1 and not ep.result.success
    assert ep.result.failure_cause == "decision limit reached"


class SlowThinker(Selector):
    """Reports 10 s of LLM latency per decision."""

    def select(self, context):
        pick = max(context.candidates, key=lambda c: c.distance)
        return Decision(candidate=pick, usage=LLMUsage(calls=1, latency_s=10.0))


def test_llm_latency_is_charged_to_the_clock_only_when_asked():
    reg = double_registry()
    reg.register("selector", "slow", SlowThinker)
    free, _ = run(reg=reg, selector={"name": "slow"})
    charged, _ = run(reg=reg, selector={"name": "slow"}, charge=True)
    assert free.result.llm.calls == free.result.decisions
    assert free.result.sim_time_s == pytest.approx(free.result.path_length_m)
    assert charged.result.sim_time_s == pytest.approx(charged.result.path_length_m + 10.0 * charged.result.decisions)


class DeclaredModelThinker(SlowThinker):
    """Brings its own model (no LLM client in the run) and says so."""

    uses_model = True


def test_latency_is_charged_by_default_whenever_a_model_is_in_use():
    reg = double_registry()
    reg.register("selector", "slow", SlowThinker)
    reg.register("selector", "declared", DeclaredModelThinker)
    pipeline = build_pipeline(double_config(selector={"name": "slow"}), registry=reg)
    free = run_episode(pipeline, DEFAULT_TASK).result  # no model in the run: nothing to charge
    assert free.sim_time_s == pytest.approx(free.path_length_m)
    pipeline = build_pipeline(double_config(selector={"name": "declared"}), registry=reg)
    own = run_episode(pipeline, DEFAULT_TASK).result
    assert own.sim_time_s == pytest.approx(own.path_length_m + 10.0 * own.decisions)

    def scripted(latency_s, **kw):
        pipeline = llm_pipeline(PlantedDetector)
        pipeline.context.llm.latency_s = latency_s
        return run_episode(pipeline, DEFAULT_TASK, loop=LoopConfig(max_decisions=3), **kw).result

    auto = scripted(2.0)  # selection, labels and memory compression all called the model
    assert auto.llm.calls > auto.decisions and auto.llm.latency_s == pytest.approx(2.0 * auto.llm.calls)
    assert auto.sim_time_s == pytest.approx(auto.path_length_m + auto.llm.latency_s)
    off = scripted(2.0, charge_llm_latency=False)  # an explicit false is still honoured
    assert off.sim_time_s == pytest.approx(off.path_length_m)


class Liar(Selector):
    def select(self, context):
        return Decision(candidate=Candidate(99, CandidateKind.GRAPH, (0.0, 0.0, 0.0)))


def test_a_selector_choosing_an_unoffered_point_is_named():
    reg = double_registry()
    reg.register("selector", "liar", Liar)
    with pytest.raises(PluginError, match="Liar"):
        run(reg=reg, selector={"name": "liar"})


class Unreachable(CandidateGenerator):
    def generate(self, pose, mapper, objects):
        return [Candidate(1, CandidateKind.GRAPH, (50.0, 50.0, 0.0), distance=60.0)]


class Nothing(CandidateGenerator):
    def generate(self, pose, mapper, objects):
        return []


def test_unreachable_waypoints_end_as_stuck_without_hanging():
    reg = double_registry()
    reg.register("candidates", "unreachable", Unreachable)
    ep, _ = run(reg=reg, candidates={"name": "unreachable"})
    assert not ep.result.success and ep.result.failure_cause.startswith("stuck")
    assert all(d["events"] == [{"event": "unreachable"}] for d in ep.decisions)
    assert len(ep.decisions) == 8 and ep.result.sim_time_s == 8.0  # each failed leg costs 1 s


class TwoPoints(CandidateGenerator):
    """An unreachable point first, a reachable one second."""

    def generate(self, pose, mapper, objects):
        return [Candidate(1, CandidateKind.GRAPH, (50.0, 50.0, 0.0), distance=60.0),
                Candidate(2, CandidateKind.GRAPH, (3.0, 2.0, 0.0), distance=1.0)]


class First(Selector):
    def select(self, context):
        return Decision(candidate=context.candidates[0])


def test_a_waypoint_that_failed_is_withheld_from_the_next_decisions():
    reg = double_registry()
    reg.register("candidates", "two", TwoPoints)
    reg.register("selector", "first", First)
    ep, _ = run(reg=reg, candidates={"name": "two"}, selector={"name": "first"}, loop=LoopConfig(max_decisions=3))
    first, second = ep.decisions[:2]
    assert first["events"] == [{"event": "unreachable"}] and len(first["candidates"]) == 2
    assert [c["xyz"][:2] for c in second["candidates"]] == [[3.0, 2.0]]
    assert second["candidates"][0]["number"] == 1 and second["travelled_m"] > 0


def test_no_candidates_ends_as_exhausted():
    reg = double_registry()
    reg.register("candidates", "nothing", Nothing)
    ep, _ = run(reg=reg, candidates={"name": "nothing"})
    assert ep.result.decisions == 0 and ep.result.failure_cause.startswith("exploration exhausted")


def test_same_seed_same_trajectory():
    a, _ = run()
    b, _ = run()
    assert a.result.trajectory == b.result.trajectory
