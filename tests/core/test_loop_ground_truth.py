"""Ground truth stays out of what the robot does: the loop asks it only where the stretch about to
be driven enters the success region, and scores the episode with it after the episode ended."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cogexplore.core.errors import PluginError
from cogexplore.core.loop import _from_here, run_episode
from cogexplore.core.pipeline import LoopConfig, build_pipeline
from cogexplore.core.types import Decision
from cogexplore.testing.doubles import (
    DEFAULT_TASK,
    TARGET_XYZ,
    FarthestFrontierSelector,
    GridWorldEnv,
    RecordingGroundTruth,
    double_config,
    double_registry,
)


class RecordingEnv(GridWorldEnv):
    """Logs every motion request into the same list its ground truth logs its uses into."""

    def reset(self, task):
        self.log: list[str] = []
        self.requests: list[float] = []
        obs = super().reset(task)
        self.recording = RecordingGroundTruth(self.gt, self.log)
        return obs

    def move_along(self, path, max_distance_m):
        self.log.append("env.move_along")
        self.requests.append(float(max_distance_m))
        return super().move_along(path, max_distance_m)

    def ground_truth(self):
        return self.recording


class LoggingSelector(FarthestFrontierSelector):
    def select(self, context):
        self.context.extras["env"].log.append("selector.select")
        return super().select(context)


def recorded_episode(loop: LoopConfig | None = None):
    reg = double_registry()
    reg.register("env", "recording", RecordingEnv)
    reg.register("selector", "logging", LoggingSelector)
    pipeline = build_pipeline(double_config(env={"name": "recording"}, selector={"name": "logging"}), registry=reg)
    pipeline.context.extras["env"] = pipeline.env
    return pipeline, run_episode(pipeline, DEFAULT_TASK, loop=loop)


def test_while_the_episode_runs_only_the_success_query_is_asked():
    pipeline, ep = recorded_episode()
    log = pipeline.env.log
    assert ep.result.success and ep.result.decisions > 1
    last_action = max(i for i, entry in enumerate(log) if entry in ("env.move_along", "selector.select"))
    during = {entry for entry in log[:last_action] if "." not in entry}
    after = log[last_action + 1:]
    assert during == {"first_success_along"}
    # Scoring (initial and final distance, the direct path, regret) comes after the last action.
    assert {"geodesic_distance", "direct_path_m"} <= set(after)


def test_regret_and_initial_distance_are_still_scored():
    pipeline, ep = recorded_episode()
    gt = pipeline.env.gt
    for d in ep.decisions:
        if "planned_m" not in d:
            continue
        here, there = np.array(d["pose"][:3]), np.array(d["chosen"]["xyz"])
        expected = d["planned_m"] + gt.geodesic_distance(there) - gt.geodesic_distance(here)
        assert d["regret_m"] == pytest.approx(expected, abs=2e-3)
    start = np.array(ep.result.trajectory[0])
    assert ep.result.soft_spl == pytest.approx(
        gt.direct_path_m / max(ep.result.path_length_m, gt.direct_path_m)) and gt.geodesic_distance(start) > 0


class PassBy(FarthestFrontierSelector):
    """A declared reference that drives past the target, 1.4 m from it, never into its 1 m region."""

    requires_ground_truth = True

    def select(self, context):
        d = super().select(context)
        path = np.array([[2.0, 2.0, 0.0], [9.0, 5.0, 0.0], [11.0, 6.6, 0.0], [19.0, 6.6, 0.0], [19.0, 2.0, 0.0]])
        return Decision(candidate=d.candidate, path=path)


@pytest.mark.parametrize("every", [1.0, 0.7])
def test_the_robot_senses_on_the_configured_cadence_only(every):
    # Old behaviour: the chunk shrank to the geodesic distance left to the goal, so passing by the
    # target the robot sensed many times more often, exactly where it helps.
    reg = double_registry()
    reg.register("env", "recording", RecordingEnv)
    reg.register("selector", "pass_by", PassBy)
    pipeline = build_pipeline(double_config(env={"name": "recording"}, selector={"name": "pass_by"}), registry=reg)
    ep = run_episode(pipeline, DEFAULT_TASK, loop=LoopConfig(max_decisions=1, sense_every_m=every))
    requests = pipeline.env.requests
    assert not ep.result.success and ep.result.path_length_m == pytest.approx(ep.decisions[0]["planned_m"], abs=1e-3)
    assert requests == [every] * len(requests)
    assert len(ep.trajectory) == 1 + math.ceil(ep.result.path_length_m / every - 1e-9)


def test_the_motion_stops_exactly_where_the_success_region_is_entered():
    pipeline, ep = recorded_episode()
    end = np.array(ep.result.trajectory[-1])
    assert float(np.linalg.norm(end[:2] - TARGET_XYZ[:2])) == pytest.approx(pipeline.env.config.success_radius_m,
                                                                            abs=1e-3)
    assert ep.result.final_distance_m == 0.0


class PathSmuggler(FarthestFrontierSelector):
    """Not a ground-truth reference, yet hands the loop a path of its own."""

    def select(self, context):
        d = super().select(context)
        return Decision(candidate=d.candidate, path=np.array([[2.0, 2.0, 0.0], [30.0, 2.0, 0.0]]))


def test_only_a_ground_truth_selector_may_hand_over_a_path():
    reg = double_registry()
    reg.register("selector", "smuggler", PathSmuggler)
    pipeline = build_pipeline(double_config(selector={"name": "smuggler"}), registry=reg)
    with pytest.raises(PluginError, match=r"selector smuggler \(PathSmuggler\) returned its own path"):
        run_episode(pipeline, DEFAULT_TASK)


class GroundTruthPath(FarthestFrontierSelector):
    """A declared reference: follows the ground truth's path."""

    requires_ground_truth = True

    def select(self, context):
        d = super().select(context)
        return Decision(candidate=d.candidate, path=context.ground_truth.shortest_path(context.pose.xyz))


def test_a_declared_reference_path_is_driven_and_stops_at_the_region():
    reg = double_registry()
    reg.register("selector", "reference", GroundTruthPath)
    pipeline = build_pipeline(double_config(selector={"name": "reference"}), registry=reg)
    ep = run_episode(pipeline, DEFAULT_TASK)
    assert ep.result.success and ep.result.decisions == 1
    # The path runs to the target's centre; the motion stops where it enters the success circle.
    gt = pipeline.env.gt
    path = _from_here(gt.shortest_path(DEFAULT_TASK.start.xyz), DEFAULT_TASK.start.xyz)
    assert ep.result.path_length_m == pytest.approx(gt.first_success_along(path), abs=1e-6)
    end = np.array(ep.result.trajectory[-1])
    assert float(np.linalg.norm(end[:2] - TARGET_XYZ[:2])) == pytest.approx(gt.radius, abs=1e-3)


def test_the_double_answers_the_success_query_exactly():
    env = GridWorldEnv()
    env.reset(DEFAULT_TASK)
    gt = env.gt
    path = np.array([[14.0, 8.0, 0.0], [20.0, 8.0, 0.0]])
    assert gt.first_success_along(path) == pytest.approx(2.0)
    assert gt.first_success_along(path[::-1]) == pytest.approx(2.0)
    assert gt.first_success_along(np.array([[17.0, 8.5, 0.0]])) == 0.0
    assert gt.first_success_along(np.array([[2.0, 2.0, 0.0], [5.0, 2.0, 0.0]])) is None


def test_the_decision_log_on_disk_carries_the_scored_regret(tmp_path):
    import json

    from double_episodes import episode_cfg

    from cogexplore.core.app import run_from_config
    from cogexplore.core.registry import registry
    from cogexplore.testing.doubles import DOUBLES

    for slot, cls in DOUBLES.items():
        registry.register(slot, "double", cls)
    try:
        result = run_from_config(episode_cfg(), tmp_path)
    finally:
        for slot in DOUBLES:
            registry.unregister(slot, "double")
    lines = [json.loads(line) for line in (tmp_path / "decisions.jsonl").read_text().splitlines()]
    assert len(lines) == result["decisions"] > 0
    assert all(isinstance(d["regret_m"], float) for d in lines if "planned_m" in d)
