"""Failure causes: one episode built to end each way, classified from what actually happened."""

from __future__ import annotations

import pytest

from cogexplore.core.interfaces import CandidateGenerator, Selector
from cogexplore.core.loop import run_episode
from cogexplore.core.pipeline import LoopConfig, build_pipeline
from cogexplore.core.types import Candidate, CandidateKind, Decision
from cogexplore.testing.doubles import DEFAULT_TASK, TARGET_XYZ, PlantedDetector, double_config, double_registry


class FrontierOnly(Selector):
    """The farthest frontier point, never an object point: it does not go to what it saw."""

    def select(self, context):
        frontiers = [c for c in context.candidates if c.kind is CandidateKind.FRONTIER] or context.candidates
        return Decision(candidate=max(frontiers, key=lambda c: (c.distance, -c.number)))


class Unreachable(CandidateGenerator):
    def generate(self, pose, mapper, objects):
        return [Candidate(1, CandidateKind.GRAPH, (50.0, 50.0, 0.0), distance=60.0)]


def episode(loop=None, time_limit_s=2700.0, **cfg):
    reg = double_registry()
    reg.register("detector", "planted", PlantedDetector)
    reg.register("selector", "frontier_only", FrontierOnly)
    reg.register("candidates", "unreachable", Unreachable)
    pipeline = build_pipeline(double_config(**cfg), registry=reg)
    return run_episode(pipeline, DEFAULT_TASK, time_limit_s=time_limit_s, loop=loop)


TARGET_XY = [float(TARGET_XYZ[0]), float(TARGET_XYZ[1])]
#: Four false positives of the target in the first room, each met on the way to the next.
DECOYS = [[5.0, 8.0], [8.0, 1.5], [2.0, 8.0], [8.0, 8.0], [5.0, 5.0]]

CASES = {
    "false-positive loop": dict(
        loop=LoopConfig(max_decisions=6), selector={"name": "frontier_only"},
        detector={"name": "planted", "points": DECOYS, "range_m": 3.0}),
    # The detector sees the real target from the start (range 17 m), nothing interrupts (threshold
    # above its confidence) and the selector never goes to an object point.
    "saw target but did not reach it": dict(
        loop=LoopConfig(max_decisions=2, interrupt_confidence=1.0), selector={"name": "frontier_only"},
        detector={"name": "double", "range_m": 17.0}),
    "stuck (waypoints unreachable)": dict(candidates={"name": "unreachable"}),
    "timeout exploring (never saw target)": dict(time_limit_s=5.0),
    "decision limit reached": dict(loop=LoopConfig(max_decisions=1)),
}


@pytest.mark.parametrize("cause", list(CASES))
def test_each_failure_cause(cause):
    ep = episode(**CASES[cause])
    assert not ep.result.success
    assert ep.result.failure_cause == cause
    assert ep.result.timeout == cause.startswith("timeout")


def test_a_track_of_another_label_beside_the_target_is_not_a_sighting():
    # A red bin right at the target's place, seen from the start: the robot never saw the target.
    # (Counting any label, this was classified "saw target but did not reach it".)
    ep = episode(loop=LoopConfig(max_decisions=2), selector={"name": "frontier_only"},
                 detector={"name": "planted", "points": [TARGET_XY], "label": "red bin", "range_m": 17.0})
    assert [o["label"] for o in ep.decisions[-1]["objects"]] == ["red bin"]
    assert ep.result.failure_cause == "decision limit reached"
