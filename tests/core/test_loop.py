"""The exploration loop, driven end to end with the exact test doubles."""

from __future__ import annotations

import numpy as np
import pytest

from cogexplore.core.errors import PluginError
from cogexplore.core.interfaces import CandidateGenerator, Selector
from cogexplore.core.loop import run_episode
from cogexplore.core.pipeline import LoopConfig, build_pipeline
from cogexplore.core.types import Candidate, CandidateKind, Decision, LLMUsage
from cogexplore.testing.doubles import DEFAULT_TASK, double_config, double_registry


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


def test_target_detection_interrupts_and_is_described_to_the_next_decision():
    ep, _ = run()
    events = [e for d in ep.decisions for e in d["events"]]
    assert any(e["event"] == "interrupt" for e in events)
    # The run ends at the target, so the interrupt text is produced; check its content directly.
    interrupting = next(d for d in ep.decisions if any(e["event"] == "interrupt" for e in d["events"]))
    assert interrupting["events"][0]["track"]["label"] == "fire extinguisher"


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
